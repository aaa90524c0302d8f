"""Every binary in both archives (issues 9 and 13): it exports exactly the FMI 2.0 and FMI 3.0
functions (one library serves both standards) and nothing else (no Rust symbols), and depends
only on the platform's system libraries. Read with LLVM's object tools (Debian's llvm, installed by scripts/setup_cross.sh), an
implementation independent of the compiler and linker that made the binaries."""

import hashlib
import re
import shutil
import struct
import subprocess
import zipfile

import pytest

# FMI 2.0.4, fmi2Functions.h: the 25 functions common to both interfaces, the 10 of Model
# Exchange and the 9 of Co-Simulation. The FMU implements both interfaces.
COMMON = """fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset
fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean
fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize
fmi2SerializeFMUstate fmi2DeSerializeFMUstate fmi2GetDirectionalDerivative""".split()
MODEL_EXCHANGE = """fmi2EnterEventMode fmi2NewDiscreteStates fmi2EnterContinuousTimeMode
fmi2CompletedIntegratorStep fmi2SetTime fmi2SetContinuousStates fmi2GetDerivatives
fmi2GetEventIndicators fmi2GetContinuousStates fmi2GetNominalsOfContinuousStates""".split()
CO_SIMULATION = """fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives fmi2DoStep fmi2CancelStep
fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus
fmi2GetStringStatus""".split()
FMI2 = set(COMMON + MODEL_EXCHANGE + CO_SIMULATION)
# FMI 3.0.2, fmi3FunctionTypes.h: every function type of the header (the FMU implements Model
# Exchange and Co-Simulation and answers the others, Scheduled Execution included, with a
# refusal).
FMI3 = set("""fmi3GetVersion fmi3SetDebugLogging fmi3InstantiateModelExchange fmi3InstantiateCoSimulation
fmi3InstantiateScheduledExecution fmi3FreeInstance fmi3EnterInitializationMode fmi3ExitInitializationMode
fmi3EnterEventMode fmi3Terminate fmi3Reset fmi3GetFloat32 fmi3GetFloat64 fmi3GetInt8 fmi3GetUInt8
fmi3GetInt16 fmi3GetUInt16 fmi3GetInt32 fmi3GetUInt32 fmi3GetInt64 fmi3GetUInt64 fmi3GetBoolean
fmi3GetString fmi3GetBinary fmi3GetClock fmi3SetFloat32 fmi3SetFloat64 fmi3SetInt8 fmi3SetUInt8
fmi3SetInt16 fmi3SetUInt16 fmi3SetInt32 fmi3SetUInt32 fmi3SetInt64 fmi3SetUInt64 fmi3SetBoolean
fmi3SetString fmi3SetBinary fmi3SetClock fmi3GetNumberOfVariableDependencies fmi3GetVariableDependencies
fmi3GetFMUState fmi3SetFMUState fmi3FreeFMUState fmi3SerializedFMUStateSize fmi3SerializeFMUState
fmi3DeserializeFMUState fmi3GetDirectionalDerivative fmi3GetAdjointDerivative fmi3EnterConfigurationMode
fmi3ExitConfigurationMode fmi3GetIntervalDecimal fmi3GetIntervalFraction fmi3GetShiftDecimal
fmi3GetShiftFraction fmi3SetIntervalDecimal fmi3SetIntervalFraction fmi3SetShiftDecimal
fmi3SetShiftFraction fmi3EvaluateDiscreteStates fmi3UpdateDiscreteStates fmi3EnterContinuousTimeMode
fmi3CompletedIntegratorStep fmi3SetTime fmi3SetContinuousStates fmi3GetContinuousStateDerivatives
fmi3GetEventIndicators fmi3GetContinuousStates fmi3GetNominalsOfContinuousStates
fmi3GetNumberOfEventIndicators fmi3GetNumberOfContinuousStates fmi3EnterStepMode
fmi3GetOutputDerivatives fmi3DoStep fmi3ActivateModelPartition""".split())
EXPORTED = FMI2 | FMI3

# System libraries each platform provides on every supported version.
SYSTEM = {
    # glibc (libc, libm, the dynamic loader) and the GCC runtime every Linux distribution has.
    "linux64": re.compile(r"^(libc\.so\.6|libm\.so\.6|libgcc_s\.so\.1|ld-linux-x86-64\.so\.2|libpthread\.so\.0|libdl\.so\.2)$"),
    "aarch64-linux": re.compile(r"^(libc\.so\.6|libm\.so\.6|libgcc_s\.so\.1|ld-linux-aarch64\.so\.1)$"),
    # Windows system DLLs (the Win32 API sets are part of Windows 10 and later).
    "win64": re.compile(r"^(kernel32|ntdll|msvcrt|bcryptprimitives|userenv|ws2_32|advapi32|api-ms-win-[a-z0-9-]+)\.dll$", re.I),
    # macOS: libSystem (which re-exports libc, libm, libpthread...) and libiconv.
    "darwin64": re.compile(r"^/usr/lib/(libSystem\.B|libiconv\.2)\.dylib$"),
}

TOOLS = {name: shutil.which(name) or shutil.which(name + "-14") for name in ("llvm-readobj", "llvm-nm", "llvm-objdump")}


def run(*args):
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout


def _binaries(fmu, out):
    if not all(TOOLS.values()):
        pytest.fail(f"LLVM object tools missing ({TOOLS}): run bash scripts/setup_cross.sh")
    found = {}
    with zipfile.ZipFile(fmu) as z:
        for name in z.namelist():
            parts = name.split("/")
            if parts[0] == "binaries" and len(parts) == 3 and parts[2]:
                found[parts[1]] = z.extract(name, out)
    return found


@pytest.fixture(scope="module")
def binaries(fmu_path, tmp_path_factory):
    return _binaries(fmu_path, tmp_path_factory.mktemp("binaries"))


@pytest.fixture(scope="module")
def binaries_fmi3(fmu3_path, tmp_path_factory):
    return _binaries(fmu3_path, tmp_path_factory.mktemp("binaries3"))


def test_the_archive_carries_every_desktop_platform(binaries):
    # scripts/test.sh packages with --platforms all; FMI 2.0 names no ARM Linux folder
    # (build_fmu/platforms.rs, Platform::fmi2_folder, says why it is left out).
    assert sorted(binaries) == ["darwin64", "linux64", "win64"]


def exports_and_dependencies(platform, path):
    """(exported names, needed libraries) per architecture slice (for FMI 3.0's thin macOS
    binaries `platform` is x86_64-darwin or aarch64-darwin: one slice)."""
    if platform in ("x86_64-darwin", "aarch64-darwin"):
        arch = {"x86_64-darwin": "x86_64", "aarch64-darwin": "arm64"}[platform]
        return {arch: _macho_slice(path, arch)}
    if platform in ("linux64", "aarch64-linux"):
        names = run(TOOLS["llvm-nm"], "-D", "--defined-only", "--format=just-symbols", path).split()
        needed = re.findall(r"NEEDED\s+Shared library: \[([^\]]+)\]", run(TOOLS["llvm-readobj"], "--dynamic-table", path))
        return {"x86_64" if platform == "linux64" else "aarch64": (set(names), needed)}
    if platform == "win64":
        names = re.findall(r"^\s*Name: (\S+)$", run(TOOLS["llvm-readobj"], "--coff-exports", path), re.M)
        needed = re.findall(r"Import \{\s*Name: (\S+)", run(TOOLS["llvm-readobj"], "--coff-imports", path))
        return {"x86_64": (set(names), needed)}
    return {arch: _macho_slice(path, arch) for arch in ("x86_64", "arm64")}


def _macho_slice(path, arch):
    names = run(TOOLS["llvm-nm"], "-gU", "--format=just-symbols", f"--arch={arch}", path).split()
    used = run(TOOLS["llvm-objdump"], "--macho", "--dylibs-used", f"--arch={arch}", path)
    needed = [line.split(" (")[0].strip() for line in used.splitlines()[1:] if line.strip()]
    # Mach-O C symbols carry a leading underscore.
    return {n[1:] if n.startswith("_") else n for n in names}, needed


def check_exports_and_dependencies(platform, path, system):
    slices = exports_and_dependencies(platform, path)
    for arch, (names, needed) in slices.items():
        assert names == EXPORTED, (f"{platform}/{arch}: extra {sorted(names - EXPORTED)[:10]}, "
                                   f"missing {sorted(EXPORTED - names)}")
        assert needed, f"{platform}/{arch}: no dependencies read"
        for lib in needed:
            if lib.startswith("@rpath/"):
                continue  # a macOS binary's own install name, listed first by --dylibs-used
            assert SYSTEM[system].match(lib), f"{platform}/{arch} depends on {lib}"
    return slices


@pytest.mark.parametrize("platform", ["linux64", "win64", "darwin64"])
def test_exports_exactly_the_fmi_functions_and_needs_only_system_libraries(binaries, platform):
    slices = check_exports_and_dependencies(platform, binaries[platform], platform)
    if platform == "darwin64":
        assert sorted(slices) == ["arm64", "x86_64"], "universal binary with both slices"


# FMI 3.0.2 section 2.5.1.4: binaries/<arch>-<sys>/, and which FMI 2.0 platform's system
# libraries each may use.
FMI3_FOLDERS = {"x86_64-linux": "linux64", "aarch64-linux": "aarch64-linux", "x86_64-windows": "win64",
                "x86_64-darwin": "darwin64", "aarch64-darwin": "darwin64"}


def test_the_fmi3_archive_carries_the_five_platform_tuples(binaries_fmi3, binaries):
    # Beside them the WebAssembly component's folder of the draft fmi-ls-wasm (section "Platform
    # Directory": binaries/wasm32-wasip2/), which test_wasm.py checks.
    assert sorted(binaries_fmi3) == sorted([*FMI3_FOLDERS, "wasm32-wasip2"])
    # One library for both standards: Linux and Windows carry the very same file in both archives.
    for folder in ("x86_64-linux", "x86_64-windows"):
        fmi2 = binaries[FMI3_FOLDERS[folder]]
        with open(binaries_fmi3[folder], "rb") as a, open(fmi2, "rb") as b:
            assert a.read() == b.read(), folder


@pytest.mark.parametrize("folder", sorted(FMI3_FOLDERS))
def test_fmi3_binaries_export_the_fmi_functions_and_need_only_system_libraries(binaries_fmi3, folder):
    kind = folder if folder.endswith("darwin") else FMI3_FOLDERS[folder]  # the file format to read
    if folder == "aarch64-linux":
        # An ELF shared object for the ARM 64-bit architecture (e_machine EM_AARCH64).
        header = run(TOOLS["llvm-readobj"], "--file-headers", binaries_fmi3[folder])
        assert re.search(r"Machine: EM_AARCH64", header), header
    check_exports_and_dependencies(kind, binaries_fmi3[folder], FMI3_FOLDERS[folder])
    if folder.endswith("darwin"):
        # A thin binary of its own architecture, named by rpath like the universal one.
        arch = "arm64" if folder.startswith("aarch64") else "x86_64"
        header = run(TOOLS["llvm-objdump"], "--macho", "--private-header", binaries_fmi3[folder])
        assert ("ARM64" if arch == "arm64" else "X86_64") in header, header
        ident = run(TOOLS["llvm-objdump"], "--macho", "--dylib-id", binaries_fmi3[folder]).split()
        assert ident[-1] == "@rpath/VibrationTable.dylib"


def test_darwin_binary_names_itself_by_rpath_and_states_its_minimum_macos(binaries):
    path = binaries["darwin64"]
    for arch, minimum in (("x86_64", "10.12"), ("arm64", "11.0")):
        ident = run(TOOLS["llvm-objdump"], "--macho", "--dylib-id", f"--arch={arch}", path).split()
        assert ident[-1] == "@rpath/VibrationTable.dylib"
        headers = run(TOOLS["llvm-objdump"], "--macho", "--private-headers", f"--arch={arch}", path)
        # The minimum stated in README.md (rustc's defaults for the two targets): LC_BUILD_VERSION's
        # minos, or LC_VERSION_MIN_MACOSX's version, which the linker writes for macOS < 10.14.
        assert re.search(r"(minos|version) " + re.escape(minimum) + r"\b", headers), f"{arch}: minimum != {minimum}"


# Apple's formats, from xnu's <mach-o/loader.h>, <mach-o/fat.h> and <kern/cs_blobs.h>: a universal
# file's big-endian fat header (FAT_MAGIC, then cputype, cpusubtype, offset, size, align per
# slice); a 64-bit Mach-O header (MH_MAGIC_64) with its load commands, LC_CODE_SIGNATURE = 0x1d
# giving the signature's file offset and size; the signature a big-endian SuperBlob (magic
# 0xfade0cc0, length, count, then (type, offset) per blob) holding a CodeDirectory (magic
# 0xfade0c02, length, version, flags, hashOffset, identOffset, nSpecialSlots, nCodeSlots,
# codeLimit, then hashSize, hashType, platform, log2 pageSize as bytes), whose code slots are the
# hashes of the slice's pages up to codeLimit. macOS on Apple silicon loads no arm64 code whose
# signature is missing or wrong.
FAT_MAGIC, MH_MAGIC_64, LC_CODE_SIGNATURE = 0xCAFEBABE, 0xFEEDFACF, 0x1D
CPU_TYPE_ARM64 = 0x0100000C
CSMAGIC_EMBEDDED_SIGNATURE, CSMAGIC_CODEDIRECTORY, CS_ADHOC, CS_HASHTYPE_SHA256 = 0xFADE0CC0, 0xFADE0C02, 0x2, 2


def arm64_slice(data):
    """The arm64 Mach-O inside a universal file, or the file itself when it is thin."""
    if struct.unpack_from(">I", data)[0] != FAT_MAGIC:
        return data
    (count,) = struct.unpack_from(">I", data, 4)
    for k in range(count):
        cputype, _, offset, size, _ = struct.unpack_from(">iIIII", data, 8 + 20 * k)
        if cputype == CPU_TYPE_ARM64:
            return data[offset:offset + size]
    raise AssertionError("no arm64 slice")


def check_adhoc_signature(macho):
    """The ad-hoc code signature of a thin Mach-O: present, covering every byte before it, and
    every page's SHA-256 as its CodeDirectory lists it."""
    magic, _, _, _, ncmds = struct.unpack_from("<IiiII", macho)
    assert magic == MH_MAGIC_64
    offset, signature = 32, None
    for _ in range(ncmds):
        cmd, size = struct.unpack_from("<II", macho, offset)
        if cmd == LC_CODE_SIGNATURE:
            signature = struct.unpack_from("<II", macho, offset + 8)
        offset += size
    assert signature is not None, "no LC_CODE_SIGNATURE"
    start, size = signature
    blob = macho[start:start + size]
    magic, _, count = struct.unpack_from(">III", blob)
    assert magic == CSMAGIC_EMBEDDED_SIGNATURE
    directories = [o for _, o in (struct.unpack_from(">II", blob, 12 + 8 * k) for k in range(count))
                   if struct.unpack_from(">I", blob, o)[0] == CSMAGIC_CODEDIRECTORY]
    assert directories, "no CodeDirectory"
    cd = directories[0]
    (_, _, _, flags, hash_offset, _, _, n_code, code_limit) = struct.unpack_from(">9I", blob, cd)
    hash_size, hash_type, _, page_log2 = struct.unpack_from(">4B", blob, cd + 36)
    assert flags & CS_ADHOC and hash_type == CS_HASHTYPE_SHA256 and hash_size == 32
    assert code_limit == start, "the signature covers the whole file before it"
    page = 1 << page_log2
    assert n_code == -(-code_limit // page)
    for k in range(n_code):
        listed = blob[cd + hash_offset + 32 * k:cd + hash_offset + 32 * (k + 1)]
        actual = hashlib.sha256(macho[k * page:min((k + 1) * page, code_limit)]).digest()
        assert listed == actual, f"page {k} of {n_code}: hash does not match"


def test_arm64_slices_carry_a_valid_adhoc_signature(binaries, binaries_fmi3):
    # The linker signs the arm64 slice; install_name_tool and strip rewrite the file after it,
    # so each must have signed it again.
    for path in (binaries["darwin64"], binaries_fmi3["aarch64-darwin"]):
        with open(path, "rb") as f:
            check_adhoc_signature(arm64_slice(f.read()))


@pytest.mark.parametrize("folder", ["linux64", "aarch64-linux"])
def test_linux_binaries_need_glibc_2_34_at_most(binaries, binaries_fmi3, folder):
    # README states glibc 2.34 as the oldest supported: built on Debian 12 (x86_64 against its
    # glibc 2.36, aarch64 against libc6-dev-arm64-cross's), each binary takes the symbol versions
    # of glibc 2.34 at most, where libpthread and libdl moved into libc.
    path = binaries[folder] if folder in binaries else binaries_fmi3[folder]
    text = run(TOOLS["llvm-objdump"], "-T", path)
    versions = {tuple(int(x) for x in v.split(".")) for v in re.findall(r"GLIBC_(\d+\.\d+(?:\.\d+)?)", text)}
    assert versions, "no GLIBC symbol versions read"
    assert max(versions) <= (2, 34), f"{folder} needs glibc {max(versions)}"


# The C library's mathematical functions (C17 section 7.12, and Apple's __sincos_stret): none
# may be imported by any binary, so that every platform computes with the one pure-Rust
# implementation (src/math.rs, issue 24) and gives the same bits. This is how the macOS slices,
# which cannot run here, are known to take the same code path as the Linux and Windows binaries
# that are compared bit for bit under Wine (tests/exchange.rs).
LIBM = {"sin", "cos", "tan", "sincos", "__sincos_stret", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh",
        "exp", "exp2", "expm1", "log", "log2", "log10", "log1p", "pow", "hypot", "cbrt", "fma", "erf", "tgamma"}


def imported_symbols(platform, path):
    """{slice: names the binary takes from other libraries}."""
    if platform in ("linux64", "aarch64-linux"):
        names = run(TOOLS["llvm-nm"], "-D", "--undefined-only", "--format=just-symbols", path).split()
        return {platform: {n.split("@")[0] for n in names}}
    if platform == "win64":
        return {"x86_64": set(re.findall(r"^\s*Symbol: (\S+)", run(TOOLS["llvm-readobj"], "--coff-imports", path), re.M))}
    arches = {"x86_64-darwin": ["x86_64"], "aarch64-darwin": ["arm64"]}.get(platform, ["x86_64", "arm64"])
    return {arch: {n[1:] if n.startswith("_") else n
                   for n in run(TOOLS["llvm-nm"], "-u", "--format=just-symbols", f"--arch={arch}", path).split()}
            for arch in arches}


@pytest.mark.parametrize("folder", ["linux64", "aarch64-linux", "win64", "darwin64", "x86_64-darwin", "aarch64-darwin"])
def test_no_binary_takes_the_platforms_mathematical_functions(binaries, binaries_fmi3, folder):
    path = binaries[folder] if folder in binaries else binaries_fmi3[folder]
    for arch, names in imported_symbols(folder, path).items():
        assert names, f"{folder}/{arch}: no imports read"
        # Also the names' variants as compilers emit them (sinf, sinl, __sin_finite, ...).
        bad = sorted(n for n in names if n in LIBM or re.sub(r"^__|(_finite|f|l)$", "", n) in LIBM)
        assert not bad, f"{folder}/{arch} imports {bad} from the platform's libm"

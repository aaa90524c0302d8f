"""The interface contract of modelDescription.xml (issue 10, items 6, 7 and 11), read with
ElementTree, independently of the Rust code that renders it:

- every value reference of release 0.2.0 (tests/value_references-0.2.0.csv, written when the
  release was cut) keeps its variable and type; value references are unique across types, equal
  between the FMI 2.0 and FMI 3.0 archives and equal to each variable's position (issue 24);
- the GUID is the 128-bit FNV-1a hash of the interface as the XML states it, recomputed here;
- every state carries the nominal that fmi2GetNominalsOfContinuousStates answers;
- every state is listed before its derivative (OMSimulator's importer assumes it).
"""

import ctypes
import pathlib
import xml.etree.ElementTree as ET
import zipfile

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def descriptions(fmu_path):
    committed = ET.parse(ROOT / "modelDescription" / "modelDescription.xml").getroot()
    with zipfile.ZipFile(fmu_path) as z:
        packaged = ET.fromstring(z.read("modelDescription.xml"))
    return {"committed": committed, "packaged": packaged}


@pytest.fixture(scope="module", params=["committed", "packaged"])
def md(request, fmu_path):
    return descriptions(fmu_path)[request.param]


def variables(md):
    """(index from 1, name, type element, ScalarVariable element) in XML order."""
    return [(i + 1, sv.get("name"), sv[0], sv) for i, sv in enumerate(md.find("ModelVariables"))]


def release_table():
    """(name, FMI 2.0 type, FMI 3.0 type, value reference) of tests/value_references-0.2.0.csv."""
    return [
        line.split(",")
        for line in (ROOT / "tests" / "value_references-0.2.0.csv").read_text().splitlines()
        if line and not line.startswith("#") and not line.startswith("name,")
    ]


def test_released_value_references_never_move(md):
    current = {name: (elem.tag, int(sv.get("valueReference"))) for _, name, elem, sv in variables(md)}
    rows = [row for row in release_table() if row[1]]
    assert len(rows) == 75
    for name, ty, _, vr in rows:
        assert name in current, f"released variable {name} is gone"
        assert current[name] == (ty, int(vr)), f"{name}: released as {ty} {vr}, now {current[name]}"


def test_value_references_are_unique_across_types_and_equal_the_positions(md):
    """Issue 24: PyFMI keys results by the number alone, so no two variables of any types share
    one; and each equals the variable's 1-based position in ModelVariables, which is also the
    FMI 2.0 ModelStructure index (FMI 2.0.4 section 2.2.8) of the variable."""
    vrs = [int(sv.get("valueReference")) for _, _, _, sv in variables(md)]
    assert len(vrs) == len(set(vrs))
    assert vrs == [index for index, _, _, _ in variables(md)]


def fnv1a_128(data: bytes) -> int:
    # FNV-1a, 128-bit parameters from the FNV reference (http://www.isthe.com/chongo/tech/comp/fnv/).
    h = 0x6C62272E07BB014262B821756295C58D
    prime = 0x0000000001000000000000000000013B
    for byte in data:
        h ^= byte
        h = (h * prime) % (1 << 128)
    return h


def test_guid_is_derived_from_the_interface(md):
    # The rule (src/fmi2/variables.rs, guid_of): one line per variable,
    # name|valueReference|type|causality|variability|initial|unit, sorted by (type, vr).
    order = {"Real": 0, "Integer": 1, "Boolean": 2}
    lines = []
    for _, name, elem, sv in variables(md):
        key = (order[elem.tag], int(sv.get("valueReference")))
        fields = [name, sv.get("valueReference"), elem.tag, sv.get("causality", "local"),
                  sv.get("variability", "continuous"), sv.get("initial", ""), elem.get("unit", "")]
        lines.append((key, "|".join(fields) + "\n"))
    h = f"{fnv1a_128(''.join(line for _, line in sorted(lines)).encode()):032x}"
    expected = "{" + f"{h[:8]}-{h[8:12]}-{h[12:16]}-{h[16:20]}-{h[20:]}" + "}"
    assert md.get("guid") == expected


def states(md):
    """Index of each state, from the derivative attributes, in state order of the ME interface."""
    by_index = {i: (name, elem) for i, name, elem, _ in variables(md)}
    derivatives = [(i, int(elem.get("derivative"))) for i, _, elem, _ in variables(md) if elem.get("derivative")]
    return by_index, derivatives


def test_every_state_comes_before_its_derivative(md):
    _, derivatives = states(md)
    assert len(derivatives) == 12
    for index, state in derivatives:
        assert state < index, f"derivative at {index} names state {state}, listed after it"


def test_states_declare_the_nominals_the_fmu_answers(md, fmu_path, tmp_path):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Model

    by_index, derivatives = states(md)
    declared = [float(by_index[state][1].get("nominal", "nan")) for _, state in derivatives]
    assert all(n > 0 for n in declared), declared
    description = read_model_description(fmu_path)
    unzipped = extract(fmu_path, str(tmp_path / "unzipped"))
    fmu = FMU2Model(guid=description.guid, unzipDirectory=unzipped,
                    modelIdentifier=description.modelExchange.modelIdentifier, instanceName="nominals")
    fmu.instantiate()
    try:
        answered = (ctypes.c_double * 12)()
        fmu.getNominalsOfContinuousStates(answered, 12)
        # The ME state vector is in the order of the derivatives in ModelStructure.
        order = [int(u.get("index")) for u in md.find("ModelStructure").find("Derivatives")]
        states_in_me_order = [dict(derivatives)[i] for i in order]
        declared_in_me_order = [float(by_index[s][1].get("nominal")) for s in states_in_me_order]
        assert list(answered) == declared_in_me_order
    finally:
        fmu.freeInstance()


def structure(md, section):
    names = [sv.get("name") for sv in md.find("ModelVariables")]
    return {
        names[int(u.get("index")) - 1]: {names[int(d) - 1] for d in u.get("dependencies", "").split()}
        for u in md.find("ModelStructure").find(section)
    }


def test_initial_unknowns_list_their_real_dependencies(md):
    # Closed forms of model-notes sections 3 and 3b: the isolators' loads on the (moving)
    # foundation are F_x = 2 cx (x1 - x0) + 2 mux (x1' - x0'), F_y likewise in y,
    # M = 2 Hi3^2 (cy (phi1 - phi0) + muy (phi1' - phi0')), and
    # the motor torque M = -2 Mmax psi Y with psi = u_supply omega_nom/omega0 (section 4b), or
    # M_ext with external_torque.
    initial = structure(md, "InitialUnknowns")
    assert initial["F_found_x"] == {"x1", "x1_dot", "x_found", "x_found_dot", "cx", "mux"}
    assert initial["F_found_y"] == {"y1", "y1_dot", "y_found", "y_found_dot", "cy", "muy"}
    assert initial["M_found"] == {"phi1", "phi1_dot", "phi_found", "phi_found_dot", "cy", "muy", "Hi3"}
    # In Continuous-Time Mode the same, without the parameters (model-notes 3b: direct feedthrough).
    outputs = structure(md, "Outputs")
    assert outputs["F_found_x"] == {"x1", "x1_dot", "x_found", "x_found_dot"}
    assert outputs["M_found"] == {"phi1", "phi1_dot", "phi_found", "phi_found_dot"}
    assert initial["M"] == {"flux_Y", "u_supply", "omega0", "omega_nom", "Mmax", "M_ext", "external_torque"}
    # Every unknown keeps at least its Continuous-Time dependencies.
    outputs = structure(md, "Outputs")
    for name, deps in initial.items():
        if name in outputs:
            assert outputs[name] <= deps, name


def test_the_fmi3_description_is_valid_for_the_fmi3_schema_and_fmpy():
    """modelDescription/modelDescription-fmi3.xml (rendered from the same variable table; the
    FMI 3.0 archive carries it with its generation time): the FMI 3.0 XSD that fmpy ships,
    and fmpy's checks (FMI 3.0 section 2.4.7: exactly one independent variable, value references
    unique across all variables)."""
    from fmpy import read_model_description
    from fmpy.validation import validate_model_description

    path = ROOT / "modelDescription" / "modelDescription-fmi3.xml"
    md3 = read_model_description(str(path), validate=True)
    assert md3.fmiVersion == "3.0"
    assert validate_model_description(md3) == []
    by_name = {v.name: v for v in md3.modelVariables}
    assert by_name["time"].causality == "independent"
    # The Float64 variables keep their FMI 2.0 value references (the contract).
    md2 = read_model_description(str(ROOT / "modelDescription" / "modelDescription.xml"))
    for v in md2.modelVariables:
        if v.type == "Real":
            assert by_name[v.name].valueReference == v.valueReference, v.name
            assert by_name[v.name].type == "Float64"


def test_fmi3_value_references_are_fmi2s_and_their_positions(fmu3_path):
    """The FMI 3.0 value references, in the committed XML and in the archive (issue 24): the
    release table's, the FMI 2.0 archive's for the same variable, unique across all types, and
    each the variable's 1-based position in the FMI 3.0 ModelVariables (`time` last), so that
    OMSimulator 3.0, which reads `dependencies` and `derivative` as positions, agrees with the
    standard's reading as value references (FMI 3.0.2 sections 2.4.7, 2.4.8). Every FMI 2.0
    variable is there with the same causality and variability."""
    with zipfile.ZipFile(fmu3_path) as z:
        packaged = ET.fromstring(z.read("modelDescription.xml"))
    committed = ET.parse(ROOT / "modelDescription" / "modelDescription-fmi3.xml").getroot()
    fmi2 = {sv.get("name"): sv for sv in ET.parse(ROOT / "modelDescription" / "modelDescription.xml").getroot().find("ModelVariables")}
    for md3 in (committed, packaged):
        listed = list(md3.find("ModelVariables"))
        by_name = {v.get("name"): v for v in listed}
        assert [int(v.get("valueReference")) for v in listed] == list(range(1, len(listed) + 1))
        assert by_name["time"].get("causality") == "independent"
        for name, _, ty3, vr in release_table():
            assert by_name[name].tag == ty3 and by_name[name].get("valueReference") == vr, name
        assert set(by_name) == set(fmi2) | {"time"}
        for name, sv in fmi2.items():
            assert by_name[name].get("valueReference") == sv.get("valueReference"), name
            for attribute in ("causality", "variability"):
                assert by_name[name].get(attribute) == sv.get(attribute), (name, attribute)
        # Every reference in ModelStructure and every derivative names a variable, by number and
        # by position alike.
        refs = [int(v.get("derivative")) for v in listed if v.get("derivative")]
        for unknown in md3.find("ModelStructure"):
            refs.append(int(unknown.get("valueReference")))
            refs += [int(d) for d in unknown.get("dependencies", "").split()]
        assert all(1 <= r <= len(listed) and listed[r - 1].get("valueReference") == str(r) for r in refs)

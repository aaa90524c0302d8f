"""A host for the FMU's WebAssembly component (fmi-ls-wasm draft, commit c1aac17) in wasmtime.

The archive's `binaries/wasm32-wasip2/<modelIdentifier>.wasm` is a component of the WIT
package `fmi:fmi3@3.0.0`; wasmtime-py's component API (wasmtime 51) runs it. The host grants it
nothing but the `callbacks` interface (its logger): no WASI.

    host = Host.from_fmu("out/VibrationTable-fmi3.fmu")
    fmu = host.instantiate_co_simulation("table", token)
    fmu.enter_initialization_mode(None, 0.0, 2.0)
    ...
    fmu.free()

Each instance method is the WIT method of the same name (`do_step` is `do-step`), with WIT's
values: a status is its name (`"ok"`, `"discard"`, ...), and a `result<T, status>` returns T or
raises `StatusError` with the status. A trap (a panic inside the component, which the build
aborts on) raises wasmtime's `Trap`: the host's Fatal.
"""

from __future__ import annotations

import zipfile
from pathlib import Path
from typing import Callable, List, Optional, Tuple

import wasmtime
import wasmtime.component as wc

PACKAGE = "fmi:fmi3@3.0.0"
PLATFORM = "wasm32-wasip2"


class StatusError(Exception):
    """A `result<_, status>` that came back with its error: the status."""

    def __init__(self, method: str, status: str):
        super().__init__(f"{method}: {status}")
        self.method = method
        self.status = status


def component_of(fmu: Path | str) -> bytes:
    """The component inside an FMI 3.0 archive (there is one per archive: its model identifier's)."""
    with zipfile.ZipFile(fmu) as z:
        names = [n for n in z.namelist() if n.startswith(f"binaries/{PLATFORM}/") and n.endswith(".wasm")]
        if len(names) != 1:
            raise ValueError(f"{fmu}: expected one binaries/{PLATFORM}/*.wasm, found {names}")
        return z.read(names[0])


class Host:
    """One component instantiated in one wasmtime store; it makes FMU instances of both kinds."""

    def __init__(self, component: bytes, log: Optional[Callable[[str, str, str, str], None]] = None,
                 config: Optional[wasmtime.Config] = None):
        self.engine = wasmtime.Engine(config) if config is not None else wasmtime.Engine()
        self.store = wasmtime.Store(self.engine)
        self.messages: List[Tuple[str, str, str, str]] = []
        self._log = log
        linker = wc.Linker(self.engine)
        with linker.root() as root:
            with root.add_instance("fmi:fmi3/callbacks@3.0.0") as callbacks:
                callbacks.add_func("log-message", self._log_message)
        self.instance = linker.instantiate(self.store, wc.Component(self.engine, component))
        self._funcs = {}

    @classmethod
    def from_fmu(cls, fmu: Path | str, **kwargs) -> "Host":
        return cls(component_of(fmu), **kwargs)

    def _log_message(self, _store, name: str, status: str, category: str, message: str) -> None:
        self.messages.append((name, status, category, message))
        if self._log is not None:
            self._log(name, status, category, message)

    def func(self, interface: str, name: str):
        key = (interface, name)
        f = self._funcs.get(key)
        if f is None:
            exported = self.instance.get_export_index(self.store, f"fmi:fmi3/{interface}@3.0.0")
            index = self.instance.get_export_index(self.store, name, exported)
            if index is None:
                raise AttributeError(f"the component exports no {name} in fmi:fmi3/{interface}")
            f = self._funcs[key] = self.instance.get_func(self.store, index)
        return f

    def call(self, interface: str, name: str, *args):
        f = self.func(interface, name)
        result = f(self.store, *args)
        f.post_return(self.store)
        return result

    def get_version(self) -> str:
        return self.call("common", "get-version")

    def instantiate_co_simulation(self, name: str, token: str, resource_path: str = "", visible: bool = False,
                                  logging_on: bool = False, event_mode_used: bool = False,
                                  early_return_allowed: bool = False, required_intermediate_variables=()):
        """The instance, or None where fmi3InstantiateCoSimulation would return NULL."""
        handle = self.call("co-simulation", "[static]co-simulation-instance.instantiate-co-simulation", name, token,
                           resource_path, visible, logging_on, event_mode_used, early_return_allowed,
                           list(required_intermediate_variables))
        return None if handle is None else Instance(self, "co-simulation", handle)

    def instantiate_model_exchange(self, name: str, token: str, resource_path: str = "", visible: bool = False,
                                   logging_on: bool = False):
        handle = self.call("model-exchange", "[static]model-exchange-instance.instantiate-model-exchange", name,
                           token, resource_path, visible, logging_on)
        return None if handle is None else Instance(self, "model-exchange", handle)


# The methods whose WIT result is `result<T, status>`: T, or StatusError.
_RESULTS = {
    "update-discrete-states", "get-number-of-variable-dependencies", "get-variable-dependencies", "get-fmu-state",
    "get-directional-derivative", "get-adjoint-derivative", "get-interval-decimal", "get-interval-fraction",
    "get-shift-decimal", "get-shift-fraction", "get-output-derivatives", "do-step",
    "get-continuous-state-derivatives", "get-event-indicators", "get-continuous-states",
    "get-nominals-of-continuous-states", "get-number-of-event-indicators", "get-number-of-continuous-states",
    "completed-integrator-step",
}
_STATUSES = {"ok", "warning", "discard", "error", "fatal"}


class Instance:
    """An FMU instance (a WIT resource); `free()` drops it (fmi3FreeInstance)."""

    def __init__(self, host: Host, interface: str, handle):
        self.host = host
        self.interface = interface
        self.resource = interface + "-instance"
        self.handle = handle

    def __getattr__(self, attribute: str):
        if attribute.startswith("_"):
            raise AttributeError(attribute)
        method = attribute.replace("_", "-")
        returns_result = method in _RESULTS or (method.startswith("get-") and method[4:] in _TYPES)
        name = f"[method]{self.resource}.{method}"
        func = self.host.func(self.interface, name)

        def call(*args):
            if self.handle is None:
                raise ValueError(f"{method}: the instance was freed")
            result = func(self.host.store, self.handle, *args)
            func.post_return(self.host.store)
            if returns_result and isinstance(result, str) and result in _STATUSES:
                raise StatusError(method, result)
            return result

        call.__name__ = attribute
        return call

    def free(self) -> None:
        if self.handle is not None:
            self.handle.drop(self.host.store)
            self.handle = None


_TYPES = {"float32", "float64", "int8", "int16", "int32", "int64", "uint8", "uint16", "uint32", "uint64", "boolean",
          "string", "binary", "clock"}


class NativeHost:
    """The same instance methods over the native library's FMI 3.0 C functions (ctypes), for a
    side-by-side run of the two bindings: each method takes and returns what the WIT method
    does, from the C call and its out-arguments."""

    STATUS = ["ok", "warning", "discard", "error", "fatal"]

    def __init__(self, library: Path | str, log: Optional[Callable[[str, str, str, str], None]] = None):
        import ctypes
        self._c = ctypes
        self.lib = ctypes.CDLL(str(library))
        self.messages: List[Tuple[str, str, str, str]] = []
        self._log = log
        self._names = {}
        callback = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)

        def log_message(environment, status, category, message):
            name = self._names.get(environment or 0, "?")
            entry = (name, self.STATUS[status], category.decode(), message.decode())
            self.messages.append(entry)
            if self._log is not None:
                self._log(*entry)

        self._callback = callback(log_message)
        L, c = self.lib, ctypes
        vp, sz, u8, f64 = c.c_void_p, c.c_size_t, c.c_uint8, c.c_double
        L.fmi3InstantiateCoSimulation.restype = vp
        L.fmi3InstantiateCoSimulation.argtypes = [c.c_char_p, c.c_char_p, c.c_char_p, u8, u8, u8, u8,
                                                  c.POINTER(c.c_uint32), sz, vp, callback, vp]
        L.fmi3InstantiateModelExchange.restype = vp
        L.fmi3InstantiateModelExchange.argtypes = [c.c_char_p, c.c_char_p, c.c_char_p, u8, u8, vp, callback]
        L.fmi3FreeInstance.argtypes = [vp]
        L.fmi3FreeInstance.restype = None
        for name in ("fmi3ExitInitializationMode", "fmi3Terminate", "fmi3Reset", "fmi3EnterEventMode",
                     "fmi3EnterContinuousTimeMode"):
            getattr(L, name).argtypes = [vp]
        L.fmi3EnterInitializationMode.argtypes = [vp, u8, f64, f64, u8, f64]
        L.fmi3DoStep.argtypes = [vp, f64, f64, u8, c.POINTER(u8), c.POINTER(u8), c.POINTER(u8), c.POINTER(f64)]
        L.fmi3SetTime.argtypes = [vp, f64]
        for name in ("fmi3GetFMUState", "fmi3FreeFMUState"):
            getattr(L, name).argtypes = [vp, c.POINTER(vp)]
        L.fmi3SetFMUState.argtypes = [vp, vp]
        L.fmi3SerializedFMUStateSize.argtypes = [vp, vp, c.POINTER(sz)]
        L.fmi3SerializeFMUState.argtypes = [vp, vp, c.POINTER(u8), sz]
        L.fmi3DeserializeFMUState.argtypes = [vp, c.POINTER(u8), sz, c.POINTER(vp)]
        self._environment = 0

    @classmethod
    def from_fmu(cls, fmu: Path | str, directory: Path | str, **kwargs) -> "NativeHost":
        """The archive's x86_64-linux library, unpacked into `directory`."""
        with zipfile.ZipFile(fmu) as z:
            names = [n for n in z.namelist() if n.startswith("binaries/x86_64-linux/") and n.endswith(".so")]
            path = Path(z.extract(names[0], directory))
        return cls(path, **kwargs)

    def _new(self, name: str) -> int:
        self._environment += 1
        self._names[self._environment] = name
        return self._environment

    def instantiate_co_simulation(self, name: str, token: str, resource_path: str = "", visible: bool = False,
                                  logging_on: bool = False, event_mode_used: bool = False,
                                  early_return_allowed: bool = False, required_intermediate_variables=()):
        required = list(required_intermediate_variables)
        array = (self._c.c_uint32 * max(len(required), 1))(*required)
        env = self._new(name)
        handle = self.lib.fmi3InstantiateCoSimulation(name.encode(), token.encode(), resource_path.encode(), visible,
                                                      logging_on, event_mode_used, early_return_allowed, array,
                                                      len(required), env, self._callback, None)
        return None if not handle else NativeInstance(self, handle, "co-simulation")

    def instantiate_model_exchange(self, name: str, token: str, resource_path: str = "", visible: bool = False,
                                   logging_on: bool = False):
        env = self._new(name)
        handle = self.lib.fmi3InstantiateModelExchange(name.encode(), token.encode(), resource_path.encode(),
                                                       visible, logging_on, env, self._callback)
        return None if not handle else NativeInstance(self, handle, "model-exchange")


class NativeInstance:
    """An instance of the native library, with the WIT methods' signatures."""

    def __init__(self, host: NativeHost, handle: int, interface: str):
        self.host, self.handle, self.interface = host, handle, interface
        self.state = host._c.c_void_p()

    def _status(self, s: int) -> str:
        return NativeHost.STATUS[s]

    def _answer(self, method: str, s: int, value):
        if s in (0, 1):
            return value
        raise StatusError(method, NativeHost.STATUS[s])

    def _array(self, ctype, values):
        values = list(values)
        return (ctype * max(len(values), 1))(*values), len(values)

    def enter_initialization_mode(self, tolerance, start_time, stop_time) -> str:
        return self._status(self.host.lib.fmi3EnterInitializationMode(
            self.handle, tolerance is not None, tolerance or 0.0, start_time, stop_time is not None, stop_time or 0.0))

    def exit_initialization_mode(self) -> str:
        return self._status(self.host.lib.fmi3ExitInitializationMode(self.handle))

    def terminate(self) -> str:
        return self._status(self.host.lib.fmi3Terminate(self.handle))

    def reset(self) -> str:
        return self._status(self.host.lib.fmi3Reset(self.handle))

    def enter_event_mode(self) -> str:
        return self._status(self.host.lib.fmi3EnterEventMode(self.handle))

    def enter_continuous_time_mode(self) -> str:
        return self._status(self.host.lib.fmi3EnterContinuousTimeMode(self.handle))

    def set_time(self, time: float) -> str:
        return self._status(self.host.lib.fmi3SetTime(self.handle, time))

    def _get(self, function: str, ctype, vrs, convert=lambda v: v):
        c = self.host._c
        refs, n = self._array(c.c_uint32, vrs)
        out = (ctype * max(n, 1))()
        s = getattr(self.host.lib, function)(c.c_void_p(self.handle), refs, c.c_size_t(n), out, c.c_size_t(n))
        return self._answer(function, s, [convert(out[i]) for i in range(n)])

    def _set(self, function: str, ctype, vrs, values) -> str:
        c = self.host._c
        refs, n = self._array(c.c_uint32, vrs)
        vals, m = self._array(ctype, values)
        return self._status(getattr(self.host.lib, function)(c.c_void_p(self.handle), refs, c.c_size_t(n), vals,
                                                             c.c_size_t(m)))

    def get_float64(self, vrs):
        return self._get("fmi3GetFloat64", self.host._c.c_double, vrs)

    def get_int32(self, vrs):
        return self._get("fmi3GetInt32", self.host._c.c_int32, vrs)

    def get_uint64(self, vrs):
        return self._get("fmi3GetUInt64", self.host._c.c_uint64, vrs)

    def get_boolean(self, vrs):
        return self._get("fmi3GetBoolean", self.host._c.c_uint8, vrs, lambda v: v != 0)

    def set_float64(self, vrs, values) -> str:
        return self._set("fmi3SetFloat64", self.host._c.c_double, vrs, values)

    def set_int32(self, vrs, values) -> str:
        return self._set("fmi3SetInt32", self.host._c.c_int32, vrs, values)

    def set_uint64(self, vrs, values) -> str:
        return self._set("fmi3SetUInt64", self.host._c.c_uint64, vrs, values)

    def set_boolean(self, vrs, values) -> str:
        return self._set("fmi3SetBoolean", self.host._c.c_uint8, vrs, [int(bool(v)) for v in values])

    def set_continuous_states(self, states) -> str:
        c = self.host._c
        vals, n = self._array(c.c_double, states)
        return self._status(self.host.lib.fmi3SetContinuousStates(c.c_void_p(self.handle), vals, c.c_size_t(n)))

    def do_step(self, t: float, h: float, no_set_prior: bool = False):
        c = self.host._c
        flags = [c.c_uint8() for _ in range(3)]
        last = c.c_double()
        s = self.host.lib.fmi3DoStep(self.handle, t, h, no_set_prior, *[c.byref(f) for f in flags], c.byref(last))
        result = wc.Record()
        for name, value in (("last-successful-time", last.value), ("event-handling-needed", bool(flags[0].value)),
                            ("terminate-simulation", bool(flags[1].value)), ("early-return", bool(flags[2].value))):
            setattr(result, name, value)
        return self._answer("do-step", s, result)

    def get_fmu_state(self) -> bytes:
        c, L = self.host._c, self.host.lib
        self._answer("get-fmu-state", L.fmi3GetFMUState(self.handle, c.byref(self.state)), None)
        size = c.c_size_t()
        self._answer("get-fmu-state", L.fmi3SerializedFMUStateSize(self.handle, self.state, c.byref(size)), None)
        data = (c.c_uint8 * size.value)()
        self._answer("get-fmu-state", L.fmi3SerializeFMUState(self.handle, self.state, data, size), None)
        return bytes(data)

    def set_fmu_state(self, state: bytes) -> str:
        c, L = self.host._c, self.host.lib
        data = (c.c_uint8 * max(len(state), 1)).from_buffer_copy(bytes(state) or b"\0")
        s = L.fmi3DeserializeFMUState(self.handle, data, len(state), c.byref(self.state))
        if s not in (0, 1):
            return self._status(s)
        return self._status(L.fmi3SetFMUState(self.handle, self.state))

    def free(self) -> None:
        if self.handle:
            self.host.lib.fmi3FreeInstance(self.handle)
            self.handle = None

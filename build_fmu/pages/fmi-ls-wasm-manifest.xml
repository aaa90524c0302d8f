<?xml version="1.0" encoding="UTF-8"?>
<!-- The draft layered standard fmi-ls-wasm (modelica/fmi-ls-wasm at c1aac17): binaries/wasm32-wasip2/ holds a WebAssembly component of the WIT package fmi:fmi3@3.0.0 that implements the worlds co-simulation-fmu and model-exchange-fmu. -->
<fmiLayeredStandardManifest xmlns:fmi-ls="http://fmi-standard.org/fmi-ls-manifest" fmi-ls:fmi-ls-name="org.modelica.fmi-ls-wasm" fmi-ls:fmi-ls-version="0.1.0" fmi-ls:fmi-ls-description="FMI Layered Standard for WebAssembly"/>

"""Where the project's files are, for the package installed in editable mode from the project's
`python/` folder (a copy uploaded to Dask workers does not use them)."""

import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "out"
TABLE_FMU = OUT / "VibrationTable.fmu"
# The same FMU as FMI 3.0 (build_fmu writes both).
TABLE_FMU3 = OUT / "VibrationTable-fmi3.fmu"
COMPANIONS = ROOT / "python" / "fmus"
EXAMPLES_OUT = OUT / "examples"

# The manual's generated sources: examples write what they print here, and its chapters include it.
BOOK_GENERATED = ROOT / "docs" / "book" / "src" / "generated"

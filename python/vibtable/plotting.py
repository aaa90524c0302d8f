"""matplotlib without a display (the examples write PNG files), and the examples' output folder."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .paths import EXAMPLES_OUT  # noqa: E402

EXAMPLES_OUT.mkdir(parents=True, exist_ok=True)

__all__ = ["plt", "EXAMPLES_OUT"]

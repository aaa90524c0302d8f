"""Work-precision diagram of the in-process CVODE benchmark (examples/cvode_peer.rs): wall time
against error for our Rodas5P step and SUNDIALS CVODE (BDF, dense solver, difference-quotient
and exact Jacobian), for the 2 s start-up and 100 s of operation. Reads benchmarks/cvode_peer.csv,
writes docs/book/src/img/cvode_peer.png (the book's picture).

    cargo run --release --example cvode_peer && .venv/bin/python python/benchmarks/plot_cvode_peer.py
"""

import csv
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    rows = list(csv.DictReader(open(ROOT / "benchmarks" / "cvode_peer.csv")))
    spans = sorted({float(r["span_s"]) for r in rows})
    fig, axes = plt.subplots(1, len(spans), figsize=(6 * len(spans), 4.6))
    for ax, span in zip(axes if len(spans) > 1 else [axes], spans):
        for method, style in [("ours: Rodas5P, DoStep per point", "o-"), ("CVODE BDF, DQ Jacobian", "s--"),
                              ("CVODE BDF, exact Jacobian", "^--")]:
            pts = [(float(r["error"]), float(r["milliseconds"]), float(r["tolerance"])) for r in rows
                   if float(r["span_s"]) == span and r["method"] == method]
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], style, label=method)
            for e, ms, tol in pts:
                ax.annotate(f"{tol:.0e}", (e, ms), fontsize=6, alpha=0.6, xytext=(3, 3), textcoords="offset points")
        ax.axvline(1e-6, color="k", lw=0.6, ls=":")
        ax.set_xlabel("largest error of y1 on the 0.01 s grid / amplitude")
        ax.set_ylabel("wall time [ms]")
        ax.set_title(f"{span:g} s from rest, same process, same model function")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.tight_layout()
    out = ROOT / "docs" / "book" / "src" / "img" / "cvode_peer.png"
    fig.savefig(out, dpi=100)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()

"""What an example prints, also written into the manual's source (docs/book/src/generated/), so
that the book shows the command's own output instead of figures retyped from it."""

import contextlib
import io
import sys

from .paths import BOOK_GENERATED


class _Tee(io.TextIOBase):
    def __init__(self, *streams):
        self.streams = streams

    def write(self, s):
        for stream in self.streams:
            stream.write(s)
        return len(s)

    def flush(self):
        for stream in self.streams:
            stream.flush()


@contextlib.contextmanager
def book_output(name):
    """Prints inside the block go to stdout as usual and, when the block completes, to
    docs/book/src/generated/<name>.txt (a failed run leaves the book's copy as it was)."""
    captured = io.StringIO()
    original = sys.stdout
    sys.stdout = _Tee(original, captured)
    try:
        yield
    finally:
        sys.stdout = original
    BOOK_GENERATED.mkdir(parents=True, exist_ok=True)
    path = BOOK_GENERATED / f"{name}.txt"
    path.write_text(captured.getvalue())
    print(f"wrote {path}")

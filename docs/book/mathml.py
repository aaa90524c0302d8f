#!/usr/bin/env python3
"""mdBook preprocessor: the book's equations as MathML, written here, rendered by the browser.

Display equations are fenced code blocks of language ``math``; inline ones are written
$`...`$ (both as GitHub renders Markdown math). Each becomes MathML Core (W3C, 2023: the
elements mrow, mi, mn, mo, mtext, mspace, msub, msup, msubsup, mfrac, msqrt, mover, mtable),
which Chromium (109+), Firefox and Safari lay out natively: no script, no font download, no
CDN. The input is a small subset of LaTeX's math mode, the one the book uses; anything else
stops the build with the offending command named, so an equation is never shown half-converted.

Only the Python standard library: the book builds wherever python3 runs.
Protocol (mdBook 0.5's preprocessor interface): `mathml.py supports <renderer>` answers by its
exit status; otherwise stdin holds the JSON pair [context, book] and stdout gets the book back.
"""

import json
import re
import sys

GREEK = {
    "alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "epsilon": "ϵ", "varepsilon": "ε", "zeta": "ζ",
    "eta": "η", "theta": "θ", "kappa": "κ", "lambda": "λ", "mu": "μ", "nu": "ν", "xi": "ξ", "pi": "π",
    "rho": "ρ", "sigma": "σ", "tau": "τ", "phi": "ϕ", "varphi": "φ", "chi": "χ", "psi": "ψ", "omega": "ω",
    "Gamma": "Γ", "Delta": "Δ", "Theta": "Θ", "Lambda": "Λ", "Xi": "Ξ", "Pi": "Π", "Sigma": "Σ",
    "Phi": "Φ", "Psi": "Ψ", "Omega": "Ω",
}
# Operators and relations: <mo>.
SYMBOLS = {
    "cdot": "⋅", "times": "×", "le": "≤", "leq": "≤", "ge": "≥", "geq": "≥", "ne": "≠", "approx": "≈",
    "to": "→", "rightarrow": "→", "Rightarrow": "⇒", "pm": "±", "sum": "∑", "int": "∫", "ll": "≪",
    "gg": "≫", "dots": "…", "ldots": "…", "cdots": "⋯", "propto": "∝", "sim": "∼", "equiv": "≡", "lvert": "|", "rvert": "|",
}
# Ordinary symbols: <mi>.
ORDINARY = {"infty": "∞", "partial": "∂", "nabla": "∇", "ell": "ℓ"}
FUNCTIONS = {"sin", "cos", "tan", "exp", "ln", "log", "max", "min", "arctan", "sgn", "det", "Re", "Im"}
SPACES = {",": "0.1667em", ";": "0.2778em", ":": "0.2222em", " ": "0.2778em", "quad": "1em", "qquad": "2em"}
ACCENTS = {"dot": "˙", "ddot": "¨", "hat": "^", "bar": "¯", "tilde": "~", "vec": "→"}
STYLES = {"mathrm": "normal", "mathbf": "bold", "mathit": "italic", "operatorname": "normal"}
ENVIRONMENTS = {"aligned", "pmatrix", "bmatrix", "matrix", "cases"}
FENCES = {"pmatrix": ("(", ")"), "bmatrix": ("[", "]"), "matrix": (None, None), "cases": ("{", None),
          "aligned": (None, None)}
OPERATOR_CHARS = "+-=<>()[]|,;:!/*.?"


class MathError(ValueError):
    """An equation outside the supported subset: the message names the construct and the text."""


def text(s):
    """Character data for MathML inside Markdown: every ASCII punctuation as a numeric entity, so
    neither HTML nor the Markdown parser (emphasis, escapes, links) reads it."""
    return "".join(c if c.isalnum() or ord(c) > 127 or c in " ." else f"&#x{ord(c):X};" for c in s)


def tokenize(src):
    """Commands (\\name or \\<one char>), braces, scripts, alignment marks, characters."""
    tokens, i = [], 0
    while i < len(src):
        c = src[i]
        if c == "\\":
            m = re.match(r"\\([A-Za-z]+)", src[i:])
            if m and m.group(1) == "text":
                # \text{...}: its characters as written, spaces included.
                j = i + len(m.group(0))
                if src[j:j + 1] != "{":
                    raise MathError(f"\\text without braces in {src!r}")
                depth, k = 1, j + 1
                while depth:
                    if k >= len(src):
                        raise MathError(f"an unclosed \\text in {src!r}")
                    depth += {"{": 1, "}": -1}.get(src[k], 0)
                    k += 1
                tokens.append(("text", src[j + 1:k - 1]))
                i = k
            elif m:
                tokens.append(("cmd", m.group(1)))
                i += len(m.group(0))
            elif src[i:i + 2] == "\\\\":
                tokens.append(("row", "\\\\"))
                i += 2
            elif i + 1 < len(src):
                tokens.append(("cmd", src[i + 1]))
                i += 2
            else:
                raise MathError(f"a lone backslash at the end of {src!r}")
        elif c.isspace():
            i += 1
        elif c.isdigit() or (c == "." and i + 1 < len(src) and src[i + 1].isdigit()):
            m = re.match(r"\d*\.?\d+|\d+", src[i:])
            tokens.append(("num", m.group(0)))
            i += len(m.group(0))
        else:
            tokens.append(("chr", c))
            i += 1
    return tokens


class Parser:
    def __init__(self, src):
        self.src = src
        self.tokens = tokenize(src)
        self.pos = 0

    def fail(self, what):
        raise MathError(f"{what} in the equation `{self.src}`")

    def peek(self):
        return self.tokens[self.pos] if self.pos < len(self.tokens) else (None, None)

    def take(self):
        tok = self.peek()
        self.pos += 1
        return tok

    def expect(self, kind, value):
        if self.take() != (kind, value):
            self.fail(f"expected {value!r}")

    def braced_word(self):
        """The letters of {name} after \\begin, \\end, \\text (spaces kept for \\text)."""
        self.expect("chr", "{")
        depth, raw = 1, []
        while True:
            kind, value = self.take()
            if kind is None:
                self.fail("an unclosed brace")
            if (kind, value) == ("chr", "}"):
                depth -= 1
                if depth == 0:
                    break
            depth += (kind, value) == ("chr", "{")
            raw.append(value if kind != "cmd" else "\\" + value)
        return raw

    def row(self, stop):
        """Atoms until one of the stop tokens (not consumed); an <mrow> when more than one."""
        items = []
        while True:
            tok = self.peek()
            if tok[0] is None or tok in stop:
                break
            if tok in (("cmd", "end"), ("cmd", "right")):
                self.fail(f"an unexpected \\{tok[1]}")
            items.append(self.scripted())
        return items

    def mrow(self, items):
        return items[0] if len(items) == 1 else "<mrow>" + "".join(items) + "</mrow>"

    def argument(self):
        """A script or command argument: a braced group or one atom."""
        if self.peek() == ("chr", "{"):
            self.take()
            items = self.row({("chr", "}")})
            self.expect("chr", "}")
            return self.mrow(items) if items else "<mrow></mrow>"
        if self.peek()[0] is None:
            self.fail("a missing argument")
        return self.atom()

    def scripted(self):
        """An atom with its primes, subscript and superscript."""
        function = self.peek()[0] == "cmd" and (self.peek()[1] in FUNCTIONS or self.peek()[1] == "operatorname")
        base = self.atom()
        sub = sup = None
        primes = 0
        while True:
            tok = self.peek()
            if tok == ("chr", "'"):
                self.take()
                primes += 1
            elif tok == ("chr", "_"):
                self.take()
                if sub is not None:
                    self.fail("a double subscript")
                sub = self.argument()
            elif tok == ("chr", "^"):
                self.take()
                if sup is not None:
                    self.fail("a double superscript")
                sup = self.argument()
            else:
                break
        if primes:
            prime = "<mo>" + "′″‴"[min(primes, 3) - 1] + "</mo>"
            sup = prime if sup is None else "<mrow>" + prime + sup + "</mrow>"
        if sub is not None and sup is not None:
            base = f"<msubsup>{base}{sub}{sup}</msubsup>"
        elif sub is not None:
            base = f"<msub>{base}{sub}</msub>"
        elif sup is not None:
            base = f"<msup>{base}{sup}</msup>"
        # A function name is followed by the invisible function application (MathML Core 3.2.4),
        # which gives it its space before the argument.
        return base + "<mo>\u2061</mo>" if function else base

    def atom(self):
        kind, value = self.take()
        if kind == "num":
            return f"<mn>{text(value)}</mn>"
        if kind == "chr":
            if value == "{":
                items = self.row({("chr", "}")})
                self.expect("chr", "}")
                return self.mrow(items) if items else "<mrow></mrow>"
            if value.isalpha():
                return f"<mi>{text(value)}</mi>"
            if value == "-":
                return "<mo>−</mo>"
            if value == "*":
                return "<mo>∗</mo>"
            if value in OPERATOR_CHARS:
                return f"<mo>{text(value)}</mo>"
            self.fail(f"the character {value!r}")
        if kind == "cmd":
            return self.command(value)
        if kind == "text":
            return f"<mtext>{text(value)}</mtext>"
        if kind == "row":
            self.fail("a line break outside an environment")
        self.fail("an incomplete equation")

    def command(self, name):
        if name in GREEK:
            letter = GREEK[name]
            return f'<mi mathvariant="normal">{letter}</mi>' if name[0].isupper() else f"<mi>{letter}</mi>"
        if name in SYMBOLS:
            return f"<mo>{SYMBOLS[name]}</mo>"
        if name in ORDINARY:
            return f"<mi>{ORDINARY[name]}</mi>"
        if name in FUNCTIONS:
            return f"<mi>{name}</mi>"
        if name in SPACES:
            return f'<mspace width="{SPACES[name]}"></mspace>'
        if name in ("{", "}", "|", "%", "#", "&", "_"):
            return f"<mo>{text(name)}</mo>" if name in "{}|" else f"<mi>{text(name)}</mi>"
        if name == "frac":
            num = self.argument()
            den = self.argument()
            return f"<mfrac>{num}{den}</mfrac>"
        if name == "sqrt":
            return f"<msqrt>{self.argument()}</msqrt>"
        if name in ACCENTS:
            return f"<mover accent=\"true\">{self.argument()}<mo>{text(ACCENTS[name])}</mo></mover>"
        if name in STYLES:
            if self.peek() != ("chr", "{"):
                self.fail(f"\\{name} without braces")
            raw = "".join(self.braced_word())
            if not re.fullmatch(r"[A-Za-z0-9]+", raw):
                self.fail(f"\\{name}{{{raw}}}: only letters and digits")
            variant = STYLES[name]
            body = f'<mi mathvariant="{variant}">{text(raw)}</mi>'
            if len(raw) > 1 and variant == "normal":
                body = f"<mi>{text(raw)}</mi>"  # multi-letter <mi> is upright by default
            return body
        if name == "left" or name == "right":
            kind, value = self.take()
            if (kind, value) == ("chr", "."):
                return "<mrow></mrow>"
            if kind == "cmd" and value in ("{", "}", "|", "lvert", "rvert"):
                value = {"lvert": "|", "rvert": "|"}.get(value, value)
            elif kind != "chr" or value not in "()[]|":
                self.fail(f"\\{name} without a delimiter")
            if name == "left":
                inner = self.row({("cmd", "right")})
                self.expect("cmd", "right")
                close = self.command("right")
                return f'<mrow><mo stretchy="true">{text(value)}</mo>{"".join(inner)}{close}</mrow>'
            return f'<mo stretchy="true">{text(value)}</mo>'
        if name == "begin":
            env = "".join(self.braced_word())
            if env not in ENVIRONMENTS:
                self.fail(f"the environment {env!r}")
            return self.environment(env)
        self.fail(f"the command \\{name}")

    def environment(self, env):
        rows, cells = [], []
        while True:
            items = self.row({("chr", "&"), ("row", "\\\\"), ("cmd", "end")})
            cells.append(items)
            tok = self.take()
            if tok == ("chr", "&"):
                continue
            rows.append(cells)
            cells = []
            if tok == ("row", "\\\\"):
                continue
            if tok == ("cmd", "end"):
                closing = "".join(self.braced_word())
                if closing != env:
                    self.fail(f"\\begin{{{env}}} closed by \\end{{{closing}}}")
                break
            self.fail(f"an unclosed \\begin{{{env}}}")
        if rows and rows[-1] == [[]]:
            rows.pop()  # a trailing \\ before \end
        align = ["right", "left"] if env == "aligned" else (["left", "left"] if env == "cases" else ["center"])
        body = ""
        for r in rows:
            body += "<mtr>"
            for j, c in enumerate(r):
                side = align[j % len(align)]
                body += f'<mtd style="text-align: {side}">{self.mrow(c) if c else ""}</mtd>'
            body += "</mtr>"
        # Fractions in aligned equations and cases at full size, as LaTeX sets them (MathML Core
        # 3.1.3.1: displaystyle on any element sets math-style for its descendants).
        style = ' displaystyle="true"' if env in ("aligned", "cases") else ""
        table = f"<mtable{style}>{body}</mtable>"
        left, right = FENCES[env]
        if left or right:
            lo = f'<mo stretchy="true">{text(left)}</mo>' if left else ""
            ro = f'<mo stretchy="true">{text(right)}</mo>' if right else ""
            return f"<mrow>{lo}{table}{ro}</mrow>"
        return table


def to_mathml(latex, display=False):
    """One equation as a <math> element (display: a block of its own)."""
    p = Parser(latex)
    items = p.row(set())
    if p.peek()[0] is not None:
        p.fail(f"an unexpected {p.peek()[1]!r}")
    attr = ' display="block"' if display else ""
    return f"<math{attr}>{p.mrow(items) if items else ''}</math>"


INLINE = re.compile(r"\$`([^`]+)`\$")
FENCE = re.compile(r"^(\s*)(`{3,}|~{3,})\s*([\w+-]*)")


def convert(markdown, where="the book"):
    """Every ```math block and $`...`$ span of a chapter in MathML; other code untouched."""
    out, lines, i = [], markdown.split("\n"), 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            out.append(INLINE.sub(lambda s: to_mathml(s.group(1)), lines[i]) if "$`" in lines[i] else lines[i])
            i += 1
            continue
        indent, fence, lang = m.groups()
        j = i + 1
        while j < len(lines) and not lines[j].strip().startswith(fence):
            j += 1
        if j == len(lines):
            raise MathError(f"an unclosed code fence at line {i + 1} of {where}")
        if lang == "math":
            try:
                element = to_mathml(" ".join(lines[i + 1:j]), display=True)
            except MathError as e:
                raise MathError(f"{e} (line {i + 1} of {where})") from None
            # An HTML block: its opening tag alone on a line, its end at the blank line after it.
            out += ["", indent + '<math display="block">', element[len('<math display="block">'):-len("</math>")],
                    "</math>", ""]
        else:
            out += lines[i:j + 1]
        i = j + 1
    return "\n".join(out)


def walk(items, fix):
    for item in items:
        chapter = item.get("Chapter") if isinstance(item, dict) else None
        if chapter is not None:
            chapter["content"] = fix(chapter["content"], chapter.get("source_path") or chapter.get("name"))
            walk(chapter.get("sub_items", []), fix)


def main(argv):
    if len(argv) > 1 and argv[1] == "supports":
        return 0 if argv[2] == "html" else 1
    context, book = json.load(sys.stdin)
    del context
    try:
        walk(book.get("items", book.get("sections", [])), convert)
    except MathError as e:
        print(f"mathml.py: {e}", file=sys.stderr)
        return 1
    json.dump(book, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

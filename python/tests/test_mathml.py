"""The book's LaTeX-to-MathML preprocessor (docs/book/mathml.py). Expected trees are written by
hand from MathML Core (W3C Recommendation 2023): section 3.1.3 (mrow), 3.2.1-3.2.4 (mi, mn, mo,
with U+2212 for the minus sign and U+2061 FUNCTION APPLICATION after a function name), 3.3.2
(mfrac), 3.3.3 (msqrt), 3.4.1 (msub, msup, msubsup), 3.4.3 (mover with accent), 3.5 (mtable);
and from mdBook's preprocessor protocol (its JSON [context, book] on stdin, the book on stdout)."""

import json
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "docs" / "book"))
import mathml  # noqa: E402


@pytest.mark.parametrize("latex,expected", [
    (r"x", "<math><mi>x</mi></math>"),
    (r"2.5", "<math><mn>2.5</mn></math>"),
    (r"a - b", "<math><mrow><mi>a</mi><mo>\u2212</mo><mi>b</mi></mrow></math>"),
    (r"\frac{a}{b}", "<math><mfrac><mi>a</mi><mi>b</mi></mfrac></math>"),
    (r"x_1^2", "<math><msubsup><mi>x</mi><mn>1</mn><mn>2</mn></msubsup></math>"),
    (r"T_D", "<math><msub><mi>T</mi><mi>D</mi></msub></math>"),
    (r"\varphi_{23}", "<math><msub><mi>\u03c6</mi><mn>23</mn></msub></math>"),
    (r"\dot X", '<math><mover accent="true"><mi>X</mi><mo>\u02d9</mo></mover></math>'),
    (r"\sqrt{2}", "<math><msqrt><mn>2</mn></msqrt></math>"),
    (r"\Omega", '<math><mi mathvariant="normal">\u03a9</mi></math>'),
    (r"\sin x", "<math><mrow><mi>sin</mi><mo>\u2061</mo><mi>x</mi></mrow></math>"),
    (r"M_\mathrm{max}", "<math><msub><mi>M</mi><mi>max</mi></msub></math>"),
    (r"y'", "<math><msup><mi>y</mi><mo>\u2032</mo></msup></math>"),
    (r"\text{if } a", "<math><mrow><mtext>if </mtext><mi>a</mi></mrow></math>"),
    (r"a = b", "<math><mrow><mi>a</mi><mo>&#x3D;</mo><mi>b</mi></mrow></math>"),
])
def test_equations_give_the_mathml_core_tree(latex, expected):
    assert mathml.to_mathml(latex) == expected


def test_aligned_rows_are_a_table_with_one_row_per_line():
    out = mathml.to_mathml(r"\begin{aligned} a &= 1 \\ b &= 2 \end{aligned}", display=True)
    assert out.startswith('<math display="block"><mtable')
    assert out.count("<mtr>") == 2 and out.count("<mtd") == 4


@pytest.mark.parametrize("latex,named", [
    (r"\unknowncommand x", r"\unknowncommand"),
    (r"\frac{a}", "missing argument"),
    (r"{a", "expected '}'"),
    (r"\begin{align} a \end{align}", "environment 'align'"),
    (r"x_1_2", "double subscript"),
])
def test_an_unsupported_equation_stops_the_build_with_its_reason(latex, named):
    with pytest.raises(mathml.MathError, match=None) as err:
        mathml.to_mathml(latex)
    assert named in str(err.value) and latex in str(err.value)


def test_markdown_specials_in_math_are_entities():
    """Inside Markdown, an inline <math> element's text must not start emphasis or an escape."""
    out = mathml.convert("see $`a*b_c`$ here")
    assert "*" not in out and "_" not in out.split("<math>")[1]
    assert out.startswith("see <math>") and out.endswith("</math> here")


def test_code_blocks_other_than_math_are_left_alone():
    md = "```sh\necho $`x`$\n```\n\n```math\nx\n```\n"
    out = mathml.convert(md)
    assert "echo $`x`$" in out
    assert '<math display="block">' in out


def test_the_preprocessor_protocol():
    """mdBook asks `supports html`, then sends [context, book] and reads the book back."""
    script = ROOT / "docs" / "book" / "mathml.py"
    assert subprocess.run([sys.executable, script, "supports", "html"]).returncode == 0
    assert subprocess.run([sys.executable, script, "supports", "epub"]).returncode != 0
    chapter = {"name": "c", "content": "$`x^2`$", "number": None, "sub_items": [], "path": "c.md",
               "source_path": "c.md", "parent_names": []}
    book = {"items": [{"Chapter": chapter}, "Separator"]}
    run = subprocess.run([sys.executable, script], input=json.dumps([{"root": "."}, book]), capture_output=True,
                         text=True, check=True)
    back = json.loads(run.stdout)
    assert back["items"][0]["Chapter"]["content"] == "<math><msup><mi>x</mi><mn>2</mn></msup></math>"
    assert back["items"][1] == "Separator"
    bad = {"items": [{"Chapter": dict(chapter, content="$`\\nope`$")}]}
    run = subprocess.run([sys.executable, script], input=json.dumps([{}, bad]), capture_output=True, text=True)
    assert run.returncode != 0 and "\\nope" in run.stderr

"""Sphinx extension: inline math in titles and table headers becomes Unicode text.

A heading such as ``## The $A_{33}/A_{11}$ rule`` is shown in places where MathJax does
not run: the sidebar of pages without math (API, Extending, References, Search), the text
of every ``{ref}`` link to it, the browser's title bar and the search index.  There it
reads as raw TeX (``\\(A_{33}\\)``) or loses its subscripts ("A {33}").  This transform
replaces each math node inside a section title, a rubric or a table header cell with the
same expression in Unicode ("A₃₃/A₁₁"), before the table of contents and the labels are
collected, so every copy of the title reads the same.

Only the small subset of TeX that titles use is converted: Greek letters, sub- and
superscripts (Unicode sub/superscript digits and letters where they exist, else the
plain characters), ``\\mathrm``, ``\\dot``, ``\\frac``, relations and a few operators.
Anything else keeps its characters without the backslashes and braces.
"""

from __future__ import annotations

import re

from docutils import nodes
from sphinx.transforms import SphinxTransform

GREEK = {
    "alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "epsilon": "ε", "varepsilon": "ε",
    "zeta": "ζ", "eta": "η", "theta": "θ", "vartheta": "ϑ", "iota": "ι", "kappa": "κ",
    "lambda": "λ", "mu": "μ", "nu": "ν", "xi": "ξ", "pi": "π", "rho": "ρ", "sigma": "σ",
    "tau": "τ", "upsilon": "υ", "phi": "φ", "varphi": "φ", "chi": "χ", "psi": "ψ",
    "omega": "ω", "Gamma": "Γ", "Delta": "Δ", "Theta": "Θ", "Lambda": "Λ", "Xi": "Ξ",
    "Pi": "Π", "Sigma": "Σ", "Phi": "Φ", "Psi": "Ψ", "Omega": "Ω",
}  # fmt: skip
SYMBOLS = {
    "le": "≤", "leq": "≤", "ge": "≥", "geq": "≥", "ne": "≠", "neq": "≠", "approx": "≈",
    "sim": "∼", "times": "×", "cdot": "·", "pm": "±", "infty": "∞", "partial": "∂",
    "to": "→", "rightarrow": "→", "propto": "∝", "prime": "′", "ldots": "…", "dots": "…",
    "deg": "°", "circ": "°", "%": "%", ",": "\u2009", ";": " ", "quad": " ", "qquad": " ",
    " ": " ", "!": "", "{": "{", "}": "}", "_": "_", "max": "max", "min": "min",
    "Re": "Re", "Im": "Im", "sin": "sin", "cos": "cos", "tan": "tan", "ln": "ln", "log": "log",
    "exp": "exp", "left": "", "right": "", "big": "", "Big": "",
}  # fmt: skip
SUB = dict(zip("0123456789+-=()aehijklmnoprstuvxβγρφχ",
               "₀₁₂₃₄₅₆₇₈₉₊₋₌₍₎ₐₑₕᵢⱼₖₗₘₙₒₚᵣₛₜᵤᵥₓᵦᵧᵨᵩᵪ"))  # fmt: skip
SUP = dict(zip("0123456789+-=()inT", "⁰¹²³⁴⁵⁶⁷⁸⁹⁺⁻⁼⁽⁾ⁱⁿᵀ"))
_WRAPPERS = ("mathrm", "text", "mathit", "mathbf", "operatorname", "textrm", "boldsymbol",
             "mathsf", "rm", "bf", "it")  # fmt: skip


def _group(s: str, i: int) -> tuple[str, int]:
    """The argument starting at ``s[i]``: a braced group, a command or one character."""
    while i < len(s) and s[i] == " ":
        i += 1
    if i >= len(s):
        return "", i
    if s[i] == "{":
        depth, j = 1, i + 1
        while j < len(s) and depth:
            depth += {"{": 1, "}": -1}.get(s[j], 0)
            j += 1
        return s[i + 1:j - 1], j
    if s[i] == "\\":
        m = re.match(r"\\([A-Za-z]+|.)", s[i:])
        return m.group(0), i + len(m.group(0))
    return s[i], i + 1


def tex_to_unicode(tex: str) -> str:
    """The TeX of an inline formula as plain Unicode text (see the module docstring).

    Parameters
    ----------
    tex : str
        The formula without its ``$`` delimiters, e.g. ``A_{33} > A_{11}``.

    Returns
    -------
    str
        e.g. ``A₃₃ > A₁₁``; ``C_{N_\\alpha}`` gives ``CNα``.
    """
    out, i = [], 0
    while i < len(tex):
        c = tex[i]
        if c == "\\":
            m = re.match(r"\\([A-Za-z]+|.)", tex[i:])
            name, i = m.group(1), i + len(m.group(0))
            if name in GREEK:
                out.append(GREEK[name])
            elif name in _WRAPPERS:
                arg, i = _group(tex, i)
                out.append(tex_to_unicode(arg))
            elif name == "frac":
                num, i = _group(tex, i)
                den, i = _group(tex, i)
                out.append(f"{tex_to_unicode(num)}/{tex_to_unicode(den)}")
            elif name in ("dot", "ddot", "hat", "bar", "tilde", "vec"):
                arg, i = _group(tex, i)
                mark = {"dot": "\u0307", "ddot": "\u0308", "hat": "\u0302", "bar": "\u0304",
                        "tilde": "\u0303", "vec": "\u20d7"}[name]  # fmt: skip
                out.append(tex_to_unicode(arg) + mark)
            elif name == "sqrt":
                arg, i = _group(tex, i)
                out.append(f"√({tex_to_unicode(arg)})")
            elif name in SYMBOLS:
                out.append(SYMBOLS[name])
            else:
                out.append(name)
        elif c in "_^":
            arg, i = _group(tex, i + 1)
            plain = tex_to_unicode(arg)
            table = SUB if c == "_" else SUP
            if plain and all(ch in table for ch in plain):
                out.append("".join(table[ch] for ch in plain))
            elif len(plain) <= 2:  # C_{N_\alpha} reads "CNα"
                out.append(plain)
            else:  # a word: A_{long} reads "A_long", x^{n+1} "x^(n+1)"
                out.append(c + (plain if c == "_" or plain.isalnum() else f"({plain})"))
        elif c in "{}":
            i += 1
        elif c == "~":
            out.append("\u00a0")
            i += 1
        else:
            out.append(c)
            i += 1
    return re.sub(r" {2,}", " ", "".join(out))


class PlainTitles(SphinxTransform):
    """Replace math in titles, rubrics and table headers by its Unicode text."""

    default_priority = 200  # before the toctree and the labels are collected (doctree-read)

    def apply(self, **kwargs) -> None:
        for parent in list(self.document.findall(lambda n: isinstance(n, (nodes.title, nodes.rubric, nodes.thead)))):
            for m in list(parent.findall(nodes.math)):
                m.replace_self(nodes.Text(tex_to_unicode(m.astext())))


def setup(app):
    app.add_transform(PlainTitles)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}

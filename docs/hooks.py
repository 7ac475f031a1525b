"""MkDocs hooks: the docstrings' Sphinx roles (``:class:`~a.b.C```), which mkdocstrings leaves as text, shown as
code (``C`` for a ``~`` role, the full name otherwise)."""

import re

_ROLE = re.compile(r":(?:py:)?(?:class|func|meth|attr|data|mod|exc|obj|const):<code>(~?)([\w.]+)(\(\))?</code>")


def _code(match: re.Match) -> str:
    tilde, name, call = match.groups()
    shown = name.rsplit(".", 1)[-1] if tilde else name
    return f"<code>{shown}{call or ''}</code>"


def on_page_content(html, page, config, files):
    return _ROLE.sub(_code, html)

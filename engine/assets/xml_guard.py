"""XML from an asset is parsed without a document type declaration.

COLLADA and BMFont's XML need no DTD, and a DTD is how XML reads other files (external
entities, which lxml resolves when pycollada finds it installed) or expands a few bytes into
gigabytes (nested entities). So a DOCTYPE is refused before any parser builds a tree.
"""

from __future__ import annotations

import xml.parsers.expat

from engine.errors import AssetError


def refuse_doctype(parser: xml.parsers.expat.XMLParserType, source: str) -> None:
    """Make ``parser`` raise an AssetError naming ``source`` at a DOCTYPE or entity."""

    def refuse(*_: object) -> None:
        raise AssetError(
            source,
            f"line {parser.CurrentLineNumber}: refuses a DOCTYPE or entity declaration "
            "(the format needs none, and they can read other files)",
        )

    parser.StartDoctypeDeclHandler = refuse
    parser.EntityDeclHandler = refuse


def parse(parser: xml.parsers.expat.XMLParserType, data: bytes, source: str) -> None:
    """Feed ``data`` to ``parser`` (guarded by :func:`refuse_doctype`); malformed XML or an
    encoding Python does not know is an AssetError naming ``source``."""
    refuse_doctype(parser, source)
    try:
        parser.Parse(data, True)
    except xml.parsers.expat.ExpatError as exc:
        message = xml.parsers.expat.ErrorString(exc.code)
        raise AssetError(source, f"line {exc.lineno}: malformed XML: {message}") from None
    except LookupError as exc:  # the XML declaration names an unknown encoding
        raise AssetError(source, f"malformed XML: {exc}") from None


def check_xml(data: bytes, source: str) -> None:
    """Parse ``data`` once with expat: well-formed, and no DOCTYPE (see the module)."""
    parse(xml.parsers.expat.ParserCreate(), data, source)

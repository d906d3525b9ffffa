"""HTML pieces of the study report: numbers as people read them, tables with worded headers,
figures with captions, and a stylesheet that keeps every table inside the page width."""

from __future__ import annotations

import base64
import html
import math

SIGNIFICANT_DIGITS = 4

# words in cells break at spaces, hyphens and underscores (Maximum_Iterations_Exceeded); on a
# narrow screen they may break anywhere, so the widest table shrinks to the page instead of
# running off it
STYLE = (
    "body{font-family:sans-serif;max-width:1100px;margin:auto;padding:0 1em;line-height:1.35}"
    "table{border-collapse:collapse;font-size:12px;margin:0.5em 0;max-width:100%}"
    "td,th{border:1px solid #bbb;padding:2px 6px}"
    "@media (max-width:1000px){td,th{overflow-wrap:anywhere}}"
    "th{background:#eee;text-align:left;vertical-align:bottom}"
    "td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}"
    "figure{margin:1.5em 0}figure img{max-width:100%;height:auto}"
    "figcaption{font-size:13px;color:#333;margin-top:0.3em}"
    ".made{font-size:12px;color:#555}"
)


def number(v) -> str:
    """A cell's text: floats to four significant digits, booleans as yes/no, missing as a dash."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.{SIGNIFICANT_DIGITS}g}"
    return str(v)


def _td(v) -> str:
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return f"<td class='num'>{html.escape(number(v))}</td>"
    return f"<td>{html.escape(number(v)).replace('_', '_<wbr>')}</td>"


def table(rows: list[dict], columns: dict[str, str]) -> str:
    """``columns`` maps each row key to its header (words and unit)."""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in columns.values())
    body = "".join("<tr>" + "".join(_td(r.get(key)) for key in columns) + "</tr>" for r in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def key_value_table(pairs: list[tuple[str, str]], headers: tuple[str, str] = ("setting", "value")) -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in headers)
    body = "".join(f"<tr><td>{html.escape(k)}</td><td>{html.escape(v)}</td></tr>" for k, v in pairs)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def figure(png: bytes, caption: str) -> str:
    src = "data:image/png;base64," + base64.b64encode(png).decode()
    text = html.escape(caption)
    return f"<figure><img alt='{text}' src='{src}'><figcaption>{text}</figcaption></figure>"

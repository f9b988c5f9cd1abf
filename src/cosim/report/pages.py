"""The report's HTML pages: one style for all of them, the study pages rendered from the Markdown the
studies write (README.md stays beside them for GitHub), and the units a reader reads the values in.

A study writes its Markdown without anything that changes from one run to the next; its HTML page,
which `cosim reproduce` generates and git ignores, carries the provenance (run time, date, commit).
"""

from __future__ import annotations

import html
import re
from datetime import datetime, timezone
from pathlib import Path

from ..results.files import atomic_write_text

#: the style of every page: tables as wide as the page at most (long words wrap), folded detail
STYLE = ("body{font-family:sans-serif;max-width:1200px;margin:auto;padding:0 12px;line-height:1.35}"
         "table{border-collapse:collapse;margin:6px 0;max-width:100%;table-layout:auto}"
         "td,th{border:1px solid #ccc;padding:2px 5px;font-size:12px;overflow-wrap:anywhere;vertical-align:top}"
         "th{background:#f3f3f3}img{max-width:100%}details{margin:3px 0}summary{cursor:pointer}"
         ".badge{display:inline-block;min-width:1.6em;text-align:center;border-radius:8px;padding:0 4px;"
         "color:#fff;font-weight:bold}.reproduced{background:#2e7d32}.fitted{background:#1565c0}"
         ".deviates{background:#c62828}.not-reproducible{background:#6d4c41}.none{background:#bbb}"
         "tr.changed td{background:#fff3c4}.reading{font-size:12px;color:#444;margin:2px 0}"
         ".provenance{font-size:12px;color:#555}")

#: a page's folded tables: a table of more rows than this is shown folded, with its row count
FOLD_ROWS = 12


def page(title: str, body: str) -> str:
    """A complete HTML page with the shared style."""
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{html.escape(title)}</title>"
            f"<style>{STYLE}</style></head><body>\n{body}\n</body></html>\n")


_INLINE = [(re.compile(r"!\[([^\]]*)\]\(([^)\s]+)\)"), lambda m: f'<img src="{_href(m.group(2))}" alt="{m.group(1)}">'),
           (re.compile(r"\[([^\]]+)\]\(([^)\s]+)\)"), lambda m: f'<a href="{_href(m.group(2))}">{m.group(1)}</a>'),
           (re.compile(r"\*\*([^*]+)\*\*"), lambda m: f"<strong>{m.group(1)}</strong>"),
           (re.compile(r"`([^`]+)`"), lambda m: f"<code>{m.group(1)}</code>")]


def _href(target: str) -> str:
    """A link of a Markdown page as its HTML page links it: another README.md is its folder's index.html."""
    return re.sub(r"(^|/)README\.md(?=$|#)", r"\1index.html", target)


def _inline(text: str) -> str:
    out = html.escape(text, quote=False)
    for pattern, replace in _INLINE:
        out = pattern.sub(replace, out)
    return out


def _cells(line: str) -> list[str]:
    return [c.strip() for c in line.strip().strip("|").split("|")]


def _table(lines: list[str]) -> str:
    head, body = _cells(lines[0]), [_cells(line) for line in lines[2:]]
    table = ("<table><tr>" + "".join(f"<th>{_inline(c)}</th>" for c in head) + "</tr>"
             + "".join("<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in row) + "</tr>" for row in body) + "</table>")
    if len(body) > FOLD_ROWS:
        return f"<details><summary>table of {len(body)} rows ({html.escape(', '.join(head[:4]))}, ...)</summary>{table}</details>"
    return table


def markdown_html(text: str) -> str:
    """The HTML of the Markdown the studies write: headings, paragraphs, pipe tables (a long one folded),
    bullet lists, images, links, bold and code spans, fenced code."""
    out: list[str] = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if not line.strip():
            i += 1
        elif line.startswith("```"):
            j = next((k for k in range(i + 1, len(lines)) if lines[k].startswith("```")), len(lines))
            out.append("<pre>" + html.escape("\n".join(lines[i + 1:j])) + "</pre>")
            i = j + 1
        elif m := re.match(r"(#{1,6})\s+(.*)", line):
            level = len(m.group(1))
            out.append(f"<h{level}>{_inline(m.group(2))}</h{level}>")
            i += 1
        elif line.lstrip().startswith("|"):
            j = i
            while j < len(lines) and lines[j].lstrip().startswith("|"):
                j += 1
            out.append(_table(lines[i:j]) if j - i >= 2 else f"<p>{_inline(line)}</p>")
            i = j
        elif re.match(r"\s*[*-]\s+", line):
            items = []
            while i < len(lines) and lines[i].strip():
                if re.match(r"\s*[*-]\s+", lines[i]):
                    items.append(re.sub(r"^\s*[*-]\s+", "", lines[i]))
                else:
                    items[-1] += " " + lines[i].strip()
                i += 1
            out.append("<ul>" + "".join(f"<li>{_inline(x)}</li>" for x in items) + "</ul>")
        else:
            para = []
            while (i < len(lines) and lines[i].strip() and not lines[i].lstrip().startswith(("|", "#", "```"))
                   and not re.match(r"\s*[*-]\s+", lines[i])):
                para.append(lines[i].strip())
                i += 1
            out.append(f"<p>{_inline(' '.join(para))}</p>")
    return "\n".join(out)


def git_commit() -> str:
    """The commit of the checkout cosim runs in (provenance of a generated page)."""
    import subprocess
    try:
        return subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, check=True,
                              timeout=10).stdout.strip()
    except Exception:
        return "unknown (not a git checkout)"


def write_study_page(out: Path, md: list[str], title: str, run_time_s: float) -> Path:
    """A study's pages: out/README.md (the Markdown, the same from one run to the next, for GitHub) and
    out/index.html (it rendered, figures inline, with the provenance: run time, date and commit). Returns
    the Markdown's path (`StudyReport.page` is the HTML beside it)."""
    text = "\n".join(md).rstrip("\n") + "\n"
    atomic_write_text(out / "README.md", text)
    when = datetime.now(timezone.utc).isoformat(timespec="seconds")
    body = (f"{markdown_html(text)}\n"
            f'<p class="provenance">Generated {html.escape(when)} in {run_time_s:.1f} s, git commit '
            f"<code>{html.escape(git_commit())}</code>.</p>")
    atomic_write_text(out / "index.html", page(title, body))
    return out / "README.md"

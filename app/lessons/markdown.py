"""A small Markdown renderer for lesson bodies, with math and ``{{…}}`` placeholders kept intact.

The subset: ``##``–``####`` headings, paragraphs, ``-``/``1.`` lists (one nested level by indentation),
``>`` block quotes, pipe tables, ``**bold**``, ``*italic*``, `` `code` ``, ``[text](url)``, inline math
``$…$``, display math ``$$…$$`` (one or more lines) and fenced blocks::

    ::: figure lab robot=lecture-2link q=0.3,0.5      (the caption follows as Markdown)
    ::: note | warning | slide | summary | details     (boxes)
    :::

Raw HTML is escaped, never passed through. Math is emitted as ``\\(…\\)`` / ``\\[…\\]`` inside
``<span class="math-inline">`` / ``<div class="math-display">`` for KaTeX's auto-render in the browser.
Placeholders are resolved by the caller's ``resolve(text, mode)`` with mode ``"text"`` (returns HTML),
``"math"`` (LaTeX) or ``"url"`` (a URL); fenced blocks by ``block(kind, args, inner_html)``.
"""

from __future__ import annotations

import html
import re
from collections.abc import Callable

Resolver = Callable[[str, str], str]
BlockHook = Callable[[str, dict[str, str], str], str]

_PH = re.compile(r"\{\{([A-Za-z_]+(?::[^{}]*)?)\}\}")
_TOKEN = re.compile("\ue000(\\d+)\ue001")
_FENCE_OPEN = re.compile(r"^:::\s*([A-Za-z][\w-]*)\s*(.*)$")
_FENCE_CLOSE = re.compile(r"^:::\s*$")
_HEADING = re.compile(r"^(#{1,4})\s+(.*)$")
_ULIST = re.compile(r"^(\s*)[-*]\s+(.*)$")
_OLIST = re.compile(r"^(\s*)(\d+)\.\s+(.*)$")


class MarkdownError(ValueError):
    """Malformed lesson Markdown (unclosed block or math); the message says where."""


def parse_args(text: str) -> dict[str, str]:
    """``robot=lecture-2link q=0.3,0.5 flag`` → ``{"robot": "lecture-2link", "q": "0.3,0.5", "flag": ""}``;
    a value may be quoted: ``title="a b"``."""
    out: dict[str, str] = {}
    for m in re.finditer(r'([\w.-]+)(?:=("([^"]*)"|\S+))?', text):
        key = m.group(1)
        val = m.group(3) if m.group(3) is not None else (m.group(2) or "")
        out[key] = val
    return out


class Renderer:
    """Render Markdown text to HTML with the hooks ``resolve`` (placeholders) and ``block`` (fences)."""

    def __init__(
        self,
        resolve: Resolver,
        block: BlockHook | None = None,
        skip: Callable[[str, dict[str, str]], bool] | None = None,
    ):
        self.resolve = resolve
        self.block = block or (lambda kind, args, inner: f'<div class="{kind}">{inner}</div>')
        self.skip = skip or (lambda kind, args: False)  # a block whose inside is not rendered at all

    # --- inline ---------------------------------------------------------------------------------
    def inline(self, text: str) -> str:
        stash: list[str] = []

        def keep(s: str) -> str:
            stash.append(s)
            return f"\ue000{len(stash) - 1}\ue001"

        def math(m: re.Match) -> str:
            tex = _PH.sub(lambda p: self.resolve(p.group(1), "math"), m.group(1))
            return keep(f'<span class="math-inline">\\({html.escape(tex, quote=False)}\\)</span>')

        def code(m: re.Match) -> str:
            return keep(f"<code>{html.escape(m.group(1))}</code>")

        s = re.sub(r"`([^`]+)`", code, text)
        s = re.sub(r"(?<![\\$])\$(?!\$)(.+?)(?<!\\)\$", math, s)
        if "$" in s.replace(r"\$", ""):
            raise MarkdownError(f"unmatched $ in: {text[:80]!r}")
        s = s.replace(r"\$", "$")

        def link(m: re.Match) -> str:
            url = _PH.sub(lambda p: self.resolve(p.group(1), "url"), m.group(2))
            if not re.match(r"^(/|#|https?://)", url):
                raise MarkdownError(f"link target must be a site path, #anchor or http(s) URL: {url!r}")
            label = self._emphasis(
                html.escape(
                    _PH.sub(lambda p: keep(self.resolve(p.group(1), "text")), m.group(1)), quote=False
                )
            )
            ext = ' rel="noopener" target="_blank"' if url.startswith("http") else ""
            return keep(f'<a href="{html.escape(url)}"{ext}>{label}</a>')

        s = re.sub(r"\[([^\]]+)\]\(([^)\s]+)\)", link, s)
        s = _PH.sub(lambda p: keep(self.resolve(p.group(1), "text")), s)
        s = self._emphasis(html.escape(s, quote=False))
        for _ in range(3):  # tokens may nest (a link label with math)
            s = _TOKEN.sub(lambda m: stash[int(m.group(1))], s)
        return s

    @staticmethod
    def _emphasis(s: str) -> str:
        s = re.sub(r"\*\*(.+?)\*\*", r"<strong>\1</strong>", s)
        return re.sub(r"(?<![\w*])\*(?!\s)(.+?)(?<!\s)\*(?![\w*])", r"<em>\1</em>", s)

    # --- blocks ---------------------------------------------------------------------------------
    def render(self, text: str) -> str:
        lines = text.replace("\r\n", "\n").split("\n")
        return "\n".join(self._blocks(lines, 0, len(lines)))

    def _blocks(self, lines: list[str], start: int, end: int) -> list[str]:
        out: list[str] = []
        i = start
        while i < end:
            line = lines[i]
            stripped = line.strip()
            if not stripped:
                i += 1
                continue
            m = _FENCE_OPEN.match(stripped)
            if m:
                close = self._fence_end(lines, i, end)
                args = parse_args(m.group(2))
                skipped = self.skip(m.group(1), args)
                inner = "" if skipped else "\n".join(self._blocks(lines, i + 1, close))
                out.append(self.block(m.group(1), args, inner))
                i = close + 1
                continue
            if _FENCE_CLOSE.match(stripped):
                raise MarkdownError(f"line {i + 1}: ':::' without an opening block")
            if stripped.startswith("$$"):
                i = self._display_math(lines, i, end, out)
                continue
            m = _HEADING.match(stripped)
            if m:
                level = len(m.group(1)) + 1
                title = m.group(2).strip()
                anchor = re.sub(r"[^\w]+", "-", _PH.sub("", title).lower()).strip("-")[:60]
                out.append(f'<h{level} id="{html.escape(anchor)}">{self.inline(title)}</h{level}>')
                i += 1
                continue
            if _ULIST.match(line) or _OLIST.match(line):
                i = self._list(lines, i, end, out)
                continue
            if stripped.startswith(">"):
                j = i
                quote = []
                while j < end and lines[j].strip().startswith(">"):
                    quote.append(lines[j].strip()[1:].lstrip())
                    j += 1
                out.append("<blockquote>" + "\n".join(self._blocks(quote, 0, len(quote))) + "</blockquote>")
                i = j
                continue
            if stripped.startswith("|"):
                i = self._table(lines, i, end, out)
                continue
            j = i
            para = []
            while j < end and lines[j].strip() and not self._starts_block(lines[j]):
                para.append(lines[j].strip())
                j += 1
            out.append(f"<p>{self.inline(' '.join(para))}</p>")
            i = j
        return out

    @staticmethod
    def _starts_block(line: str) -> bool:
        s = line.strip()
        return bool(
            _FENCE_OPEN.match(s)
            or _FENCE_CLOSE.match(s)
            or s.startswith("$$")
            or _HEADING.match(s)
            or _ULIST.match(line)
            or _OLIST.match(line)
            or s.startswith(">")
            or s.startswith("|")
        )

    @staticmethod
    def _fence_end(lines: list[str], i: int, end: int) -> int:
        depth = 0
        for j in range(i, end):
            s = lines[j].strip()
            if _FENCE_OPEN.match(s):
                depth += 1
            elif _FENCE_CLOSE.match(s):
                depth -= 1
                if depth == 0:
                    return j
        raise MarkdownError(f"line {i + 1}: block '{lines[i].strip()}' is not closed with ':::'")

    def _display_math(self, lines: list[str], i: int, end: int, out: list[str]) -> int:
        first = lines[i].strip()[2:]
        body: list[str] = []
        j = i
        if first.rstrip().endswith("$$") and first.strip() != "":
            body.append(first.rstrip()[:-2])
        else:
            body.append(first)
            j += 1
            while j < end and not lines[j].rstrip().endswith("$$"):
                body.append(lines[j])
                j += 1
            if j >= end:
                raise MarkdownError(f"line {i + 1}: display math '$$' is not closed")
            body.append(lines[j].rstrip()[:-2])
        tex = "\n".join(b for b in body if b.strip())
        tex = _PH.sub(lambda p: self.resolve(p.group(1), "math"), tex)
        out.append(f'<div class="math-display">\\[{html.escape(tex, quote=False)}\\]</div>')
        return j + 1

    def _list(self, lines: list[str], i: int, end: int, out: list[str]) -> int:
        m = _ULIST.match(lines[i]) or _OLIST.match(lines[i])
        indent = len(m.group(1))
        ordered = bool(_OLIST.match(lines[i])) and not _ULIST.match(lines[i])
        items: list[list[str]] = []
        j = i
        while j < end:
            line = lines[j]
            if not line.strip():
                # a blank line ends the list unless the next line continues it
                if j + 1 < end and (
                    self._item(lines[j + 1], indent, ordered) or _indent(lines[j + 1]) > indent
                ):
                    j += 1
                    continue
                break
            item = self._item(line, indent, ordered)
            if item is not None:
                items.append([item])
            elif _indent(line) > indent and items:
                items[-1].append(line[indent + 2 :] if len(line) > indent + 2 else line.strip())
            else:
                break
            j += 1
        tag = "ol" if ordered else "ul"
        html_items = []
        for it in items:
            head, rest = it[0], it[1:]
            inner = self.inline(head)
            if rest:
                cont = [r for r in rest]
                # continuation text of the item vs a nested block
                k = 0
                extra = []
                while k < len(cont) and cont[k].strip() and not self._starts_block(cont[k]):
                    extra.append(cont[k].strip())
                    k += 1
                if extra:
                    inner = self.inline(head + " " + " ".join(extra))
                if k < len(cont):
                    inner += "\n" + "\n".join(self._blocks(cont, k, len(cont)))
            html_items.append(f"<li>{inner}</li>")
        out.append(f"<{tag}>" + "".join(html_items) + f"</{tag}>")
        return j

    @staticmethod
    def _item(line: str, indent: int, ordered: bool) -> str | None:
        m = (_OLIST if ordered else _ULIST).match(line)
        if m and len(m.group(1)) == indent:
            return m.group(3) if ordered else m.group(2)
        return None

    def _table(self, lines: list[str], i: int, end: int, out: list[str]) -> int:
        rows = []
        j = i
        while j < end and lines[j].strip().startswith("|"):
            rows.append(lines[j].strip())
            j += 1

        def cells(row: str) -> list[str]:
            body = row.strip().strip("|")
            parts, buf, in_math = [], "", False
            for ch in body:  # a '|' inside $…$ (e.g. |x|) does not split cells
                if ch == "$":
                    in_math = not in_math
                if ch == "|" and not in_math:
                    parts.append(buf.strip())
                    buf = ""
                else:
                    buf += ch
            parts.append(buf.strip())
            return parts

        head = cells(rows[0])
        body_rows = rows[1:]
        if body_rows and re.match(r"^\|?\s*:?-{2,}", body_rows[0]):
            body_rows = body_rows[1:]
        th = "".join(f"<th>{self.inline(c)}</th>" for c in head)
        trs = "".join(
            "<tr>" + "".join(f"<td>{self.inline(c)}</td>" for c in cells(r)) + "</tr>" for r in body_rows
        )
        out.append(
            f'<div class="table-scroll"><table class="lesson-table"><thead><tr>{th}</tr></thead>'
            f"<tbody>{trs}</tbody></table></div>"
        )
        return j


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip(" "))

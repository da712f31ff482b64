"""The report's contents and list of tables, read from its rendered HTML: the numbered
headings (``h1.chapter``, ``h2.section``) and the numbered tables (``table.numbered``) that
:func:`campaign.report.render.render_with_contents` gives the second render as ``toc`` and
``tables``.
"""

from __future__ import annotations


def headings(html: str) -> list[dict]:
    """The numbered headings of a rendered document: ``h1.chapter`` and ``h2.section`` with
    an id, as ``{'kind': 'chapter'|'section', 'id', 'title'}``, in order."""
    from html.parser import HTMLParser

    class Collect(HTMLParser):
        def __init__(self):
            super().__init__(convert_charrefs=True)
            self.out, self.cur = [], None

        def handle_starttag(self, tag, attrs):
            a = dict(attrs)
            classes = (a.get("class") or "").split()
            kind = {"h1": "chapter", "h2": "section"}.get(tag)
            if kind and kind in classes and a.get("id"):
                self.cur = {"kind": kind, "id": a["id"], "title": "", "tag": tag}

        def handle_endtag(self, tag):
            if self.cur is not None and tag == self.cur["tag"]:
                self.cur["title"] = " ".join(self.cur["title"].split())
                del self.cur["tag"]
                self.out.append(self.cur)
                self.cur = None

        def handle_data(self, data):
            if self.cur is not None:
                self.cur["title"] += data

    p = Collect()
    p.feed(html)
    return p.out


def numbered_tables(html: str) -> list[dict]:
    """The numbered tables of a rendered document (``table.numbered`` with an id), as
    ``{'id', 'caption'}`` in order: the list of tables."""
    from html.parser import HTMLParser

    class Collect(HTMLParser):
        def __init__(self):
            super().__init__(convert_charrefs=True)
            self.out, self.cur, self.in_caption = [], None, False

        def handle_starttag(self, tag, attrs):
            a = dict(attrs)
            if tag == "table" and "numbered" in (a.get("class") or "").split() and a.get("id"):
                self.cur = {"id": a["id"], "caption": ""}
                self.out.append(self.cur)
            elif tag == "caption" and self.cur is not None:
                self.in_caption = True

        def handle_endtag(self, tag):
            if tag == "caption" and self.in_caption:
                self.in_caption = False
                self.cur["caption"] = " ".join(self.cur["caption"].split())
                self.cur = None
            elif tag == "table":
                self.cur = None

        def handle_data(self, data):
            if self.in_caption and self.cur is not None:
                self.cur["caption"] += data

    p = Collect()
    p.feed(html)
    return p.out

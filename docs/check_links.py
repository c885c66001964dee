#!/usr/bin/python3
"""Checks that every relative link of the built HTML site resolves: the file it names exists
under the site, and its #fragment is an id in that file. Sphinx and myst already warn about the
cross-references they resolve; this catches what they pass through unchecked (a raw relative
link, an anchor into a generated page, an image path).

Usage: check_links.py HTML_DIR      (exit 1 naming every broken link)"""
import html.parser
import os
import sys
import urllib.parse


class Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.links, self.ids = [], set()

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(a["id"])
        if tag == "a" and a.get("name"):
            self.ids.add(a["name"])
        for key in ("href", "src"):
            if a.get(key):
                self.links.append(a[key])


def parse(path):
    p = Page()
    with open(path, encoding="utf-8") as f:
        p.feed(f.read())
    return p


def broken_links(site):
    pages = {}
    for d, _, files in os.walk(site):
        for name in files:
            if name.endswith(".html"):
                path = os.path.normpath(os.path.join(d, name))
                pages[path] = parse(path)
    broken = []
    for path, page in sorted(pages.items()):
        for link in page.links:
            u = urllib.parse.urlsplit(link)
            if u.scheme or u.netloc or link.startswith(("mailto:", "javascript:")):
                continue  # external: not this check's business
            target = path if not u.path else os.path.normpath(
                os.path.join(os.path.dirname(path), urllib.parse.unquote(u.path)))
            if os.path.isdir(target):
                target = os.path.join(target, "index.html")
            if not os.path.exists(target):
                broken.append(f"{os.path.relpath(path, site)}: {link} (no file {os.path.relpath(target, site)})")
            elif u.fragment and target.endswith(".html"):
                ids = pages[target].ids if target in pages else parse(target).ids
                if urllib.parse.unquote(u.fragment) not in ids:
                    broken.append(f"{os.path.relpath(path, site)}: {link} (no id '{u.fragment}')")
    return broken, len(pages)


def main(argv):
    if len(argv) != 2:
        sys.exit(__doc__)
    broken, n = broken_links(argv[1])
    for b in broken:
        print(f"check_links: broken link in {b}", file=sys.stderr)
    print(f"check_links: {n} pages, {len(broken)} broken relative links")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

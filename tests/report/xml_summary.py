#!/usr/bin/env python3
"""Parses an XML document (an SVG picture or the polyglot report page) with the standard
library's parser and prints one JSON object on stdout: {"ok": true, "root": tag, "elements":
[[tag, class, {data-* attributes}], ...]} for every element with a class attribute, in document
order, or {"ok": false, "error": message} when the document is not well-formed XML."""
import json
import sys
import xml.etree.ElementTree as ET


def local(tag):
    return tag.split("}")[-1]


def main():
    try:
        root = ET.parse(sys.argv[1]).getroot()
    except (ET.ParseError, OSError) as error:
        print(json.dumps({"ok": False, "error": str(error)}))
        return
    elements = []
    for element in root.iter():
        if "class" in element.attrib:
            data = {k: v for k, v in element.attrib.items() if k.startswith("data-")}
            elements.append([local(element.tag), element.attrib["class"], data])
    print(json.dumps({"ok": True, "root": local(root.tag), "elements": elements}))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Writes docs/api.md, the API reference, from proto/sextant/v1/sextant.proto and its comments.

    tools/api_doc.py [--protoc PROTOC] [--check] [--out docs/api.md]

protoc itself reads the proto (--include_source_info keeps every comment) and decodes the
descriptor set it wrote to protobuf text format, which this script reads: the reference cannot
drift from what the compiler sees. --check regenerates in memory and fails (exit 1, with a
diff) when docs/api.md is not what the proto says. Standard library only.
"""

import argparse
import difflib
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PROTO = "sextant/v1/sextant.proto"

SCALARS = {
    "TYPE_DOUBLE": "double", "TYPE_FLOAT": "float", "TYPE_INT64": "int64",
    "TYPE_UINT64": "uint64", "TYPE_INT32": "int32", "TYPE_FIXED64": "fixed64",
    "TYPE_FIXED32": "fixed32", "TYPE_BOOL": "bool", "TYPE_STRING": "string",
    "TYPE_BYTES": "bytes", "TYPE_UINT32": "uint32", "TYPE_SFIXED32": "sfixed32",
    "TYPE_SFIXED64": "sfixed64", "TYPE_SINT32": "sint32", "TYPE_SINT64": "sint64",
}


# --- protobuf text format (as protoc --decode prints it) -------------------------------------

TOKEN = re.compile(r'\s*(?:([A-Za-z_][A-Za-z0-9_]*)|(-?[0-9][0-9.eE+-]*)|("(?:[^"\\]|\\.)*")|([:{}]))')


def unescape(literal):
    """A C-escaped string literal (octal bytes for UTF-8) to text."""
    body = literal[1:-1]
    out = bytearray()
    i = 0
    simple = {"n": 10, "t": 9, "r": 13, "\\": 92, "'": 39, '"': 34}
    while i < len(body):
        c = body[i]
        if c != "\\":
            out += c.encode("utf-8")
            i += 1
            continue
        n = body[i + 1]
        if n in simple:
            out.append(simple[n])
            i += 2
        elif n in "01234567":
            j = i + 1
            while j < len(body) and j < i + 4 and body[j] in "01234567":
                j += 1
            out.append(int(body[i + 1:j], 8))
            i = j
        elif n == "x":
            j = i + 2
            while j < len(body) and j < i + 4 and body[j] in "0123456789abcdefABCDEF":
                j += 1
            out.append(int(body[i + 2:j], 16))
            i = j
        else:
            raise ValueError("unknown escape \\%s" % n)
    return out.decode("utf-8")


def parse_text(text):
    tokens = []
    pos = 0
    while pos < len(text):
        m = TOKEN.match(text, pos)
        if not m or m.end() == pos:
            if text[pos:].strip() == "":
                break
            raise ValueError("cannot read descriptor text at offset %d" % pos)
        pos = m.end()
        ident, number, string, punct = m.groups()
        if ident is not None:
            tokens.append(("id", ident))
        elif number is not None:
            tokens.append(("num", number))
        elif string is not None:
            tokens.append(("str", unescape(string)))
        elif punct is not None:
            tokens.append(("p", punct))

    def message(i):
        fields = {}
        while i < len(tokens) and tokens[i] != ("p", "}"):
            kind, name = tokens[i]
            assert kind == "id", tokens[i]
            i += 1
            if tokens[i] == ("p", ":"):
                i += 1
                kind, value = tokens[i]
                i += 1
                if kind == "str":  # adjacent literals concatenate
                    while i < len(tokens) and tokens[i][0] == "str":
                        value += tokens[i][1]
                        i += 1
                elif kind == "num":
                    value = int(value) if re.fullmatch(r"-?[0-9]+", value) else float(value)
                fields.setdefault(name, []).append(value)
            else:
                assert tokens[i] == ("p", "{"), tokens[i]
                sub, i = message(i + 1)
                i += 1  # "}"
                fields.setdefault(name, []).append(sub)
        return fields, i

    root, _ = message(0)
    return root


def one(msg, key, default=None):
    values = msg.get(key)
    return values[0] if values else default


# --- rendering -------------------------------------------------------------------------------

def clean(comment):
    """Comment text as protoc gives it (each line with its leading space) to lines."""
    if not comment:
        return []
    lines = [l[1:] if l.startswith(" ") else l for l in comment.rstrip("\n").split("\n")]
    return lines


def prose(comment):
    """Markdown for a block comment: paragraphs, and indented lines kept as they are."""
    out, pre = [], []
    for line in clean(comment):
        if line.startswith("  "):
            pre.append(line)
            continue
        if pre:
            out += ["", "```text"] + pre + ["```", ""]
            pre = []
        out.append(line)
    if pre:
        out += ["", "```text"] + pre + ["```"]
    return "\n".join(out).strip("\n")


def cell(comment):
    return " ".join(l.strip() for l in clean(comment)).replace("|", "\\|")


def anchor(name):
    return name.lower()


def type_of(field, optional=False):
    """`optional`: the field is alone in a oneof (presence, as proto3 `optional`)."""
    t = one(field, "type")
    if t in ("TYPE_MESSAGE", "TYPE_ENUM"):
        name = one(field, "type_name").split(".")[-1]
        base = "[%s](#%s)" % (name, anchor(name))
    else:
        base = SCALARS.get(t, t)
    if one(field, "label") == "LABEL_REPEATED":
        return "repeated " + base
    if optional or one(field, "proto3_optional") == "true":
        return "optional " + base
    return base


def render(fds):
    f = fds["file"][0]
    comments = {}
    for loc in one(f, "source_code_info", {}).get("location", []):
        path = tuple(loc.get("path", []))
        comments[path] = (one(loc, "leading_comments", ""), one(loc, "trailing_comments", ""),
                          loc.get("leading_detached_comments", []), loc.get("span", [0]))

    def doc(path):
        lead, trail, _, _ = comments.get(path, ("", "", [], [0]))
        return "\n".join(x for x in (lead.strip("\n"), trail.strip("\n")) if x)

    def section(path):
        """The '// ---- \\n // Heading' comment just before an element, if any."""
        for block in comments.get(path, ("", "", [], [0]))[2]:
            lines = [l.strip() for l in clean(block) if l.strip()]
            if lines and set(lines[0]) == {"-"}:
                return " ".join(lines[1:]) or None
        return None

    out = ["# API reference: `sextant.v1`", "",
           "Generated from `proto/%s` (its comments) by `tools/api_doc.py`; do not edit by hand. "
           "`tools/api_doc.py --check` (the CTest `api_doc_up_to_date`) fails when this file and "
           "the proto disagree." % PROTO, ""]
    out += [prose(comments.get((12,), ("",))[0]), ""]

    for si, svc in enumerate(f.get("service", [])):
        out += ["## Service `%s`" % one(svc, "name"), ""]
        if doc((6, si)):
            out += [prose(doc((6, si))), ""]
        out += ["| RPC | request | response | |", "|---|---|---|---|"]
        for mi, m in enumerate(svc.get("method", [])):
            req = one(m, "input_type").split(".")[-1]
            resp = one(m, "output_type").split(".")[-1]
            stream = "stream " if one(m, "server_streaming") == "true" else ""
            out.append("| `%s` | [%s](#%s) | %s[%s](#%s) | %s |" % (
                one(m, "name"), req, anchor(req), stream, resp, anchor(resp),
                cell(doc((6, si, 2, mi)))))
        out.append("")

    # Messages and enums in the order of the file, under the file's own section headings.
    items = []
    for i, m in enumerate(f.get("message_type", [])):
        items.append((comments[(4, i)][3][0], "message", i, m))
    for i, e in enumerate(f.get("enum_type", [])):
        items.append((comments[(5, i)][3][0], "enum", i, e))
    items.sort(key=lambda x: x[0])
    for _, kind, i, item in items:
        tag = 4 if kind == "message" else 5
        heading = section((tag, i))
        if heading:
            out += ["## %s" % heading, ""]
        name = one(item, "name")
        out += ['<a id="%s"></a>' % anchor(name), "### %s `%s`" % (kind, name), ""]
        if doc((tag, i)):
            out += [prose(doc((tag, i))), ""]
        if kind == "message":
            fields = item.get("field", [])
            if not fields:
                out += ["(no fields)", ""]
                continue
            oneofs = [one(o, "name") for o in item.get("oneof_decl", [])]
            out += ["| field | type | # | description |", "|---|---|---:|---|"]
            members = {}
            for fld in fields:
                idx = one(fld, "oneof_index")
                if idx is not None:
                    members[idx] = members.get(idx, 0) + 1
            for fi, fld in enumerate(fields):
                desc = cell(doc((4, i, 2, fi)))
                idx = one(fld, "oneof_index")
                # A one-field oneof is how this proto writes an optional field (older protoc
                # refuse proto3 `optional`): shown as optional, not as a choice.
                alone = idx is not None and members[idx] == 1
                if idx is not None and not alone and one(fld, "proto3_optional") != "true":
                    desc = ("one of `%s`. " % oneofs[idx] + desc).strip()
                out.append("| `%s` | %s | %d | %s |" % (one(fld, "name"), type_of(fld, alone),
                                                        one(fld, "number"), desc))
        else:
            out += ["| value | # | description |", "|---|---:|---|"]
            for vi, v in enumerate(item.get("value", [])):
                out.append("| `%s` | %d | %s |" % (one(v, "name"), one(v, "number"),
                                                   cell(doc((5, i, 2, vi)))))
        out.append("")
    return "\n".join(out).rstrip("\n") + "\n"


def generate(protoc):
    with tempfile.TemporaryDirectory() as tmp:
        ds = os.path.join(tmp, "sextant.desc")
        subprocess.run([protoc, "--include_source_info", "--descriptor_set_out=" + ds,
                        "-I", os.path.join(ROOT, "proto"), os.path.join(ROOT, "proto", PROTO)],
                       check=True)
        with open(ds, "rb") as f:
            text = subprocess.run([protoc, "-I", "/usr/include",
                                   "--decode=google.protobuf.FileDescriptorSet",
                                   "google/protobuf/descriptor.proto"], input=f.read(),
                                  capture_output=True, check=True).stdout.decode("utf-8")
    return render(parse_text(text))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--protoc", default="protoc")
    ap.add_argument("--check", action="store_true", help="fail when the file is out of date")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "api.md"))
    args = ap.parse_args()
    text = generate(args.protoc)
    if args.check:
        try:
            with open(args.out) as f:
                current = f.read()
        except FileNotFoundError:
            current = ""
        if current != text:
            sys.stdout.writelines(difflib.unified_diff(
                current.splitlines(True), text.splitlines(True), args.out, "from the proto"))
            print("%s is out of date: run tools/api_doc.py" % args.out, file=sys.stderr)
            return 1
        return 0
    with open(args.out, "w") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

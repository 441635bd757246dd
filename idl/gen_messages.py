#!/usr/bin/env python3
"""Generates the application's message structs and field lists from the IDL, so that a message is written
once, in idl/. The vendors' own generators (idlc, fastddsgen) make the wire types from the same files.

Usage: gen_messages.py OUT_DIR FILE.idl...   (files in dependency order)
Writes OUT_DIR/dtrrt/transport/messages.hpp and OUT_DIR/dtrrt/transport/message_lists.hpp, plus
OUT_DIR/dtrrt/transport/idl_headers_cyclonedds.h and idl_headers_fastdds.h (the generated vendor headers to
include), each only when its text changed, so that nothing rebuilds for nothing.

It reads the subset of IDL 4 the project writes, and refuses anything else with the file and line:
  module PKG { module KIND { module dds_ { @final struct NAME_ { FIELD; ... }; }; }; };
  module PKG { module KIND { module NAME_Constants { const TYPE NAME = VALUE; }; }; };
  KIND: msg, srv or action, as rosidl names them (nav2_msgs::action::dds_::NavigateToPose_Goal_).
  FIELD: [@default(VALUE)] TYPE name[;|[N];]   TYPE: a primitive, string[<N>], sequence<TYPE[, N]>, or
  PKG::KIND::dds_::NAME_. A trailing // comment is kept for the C++ field.
"""
import os
import re
import sys

PRIMITIVES = {
    "double": "double", "float": "float", "boolean": "bool", "char": "char", "octet": "uint8_t",
    "int8": "int8_t", "uint8": "uint8_t", "int16": "int16_t", "uint16": "uint16_t", "int32": "int32_t",
    "uint32": "uint32_t", "int64": "int64_t", "uint64": "uint64_t",
}


class IdlError(Exception):
    pass


class Field:
    def __init__(self, name, cpp_type, bound, default, comment, array):
        self.name, self.cpp_type, self.bound = name, cpp_type, bound
        self.default, self.comment, self.array = default, comment, array


class Struct:
    def __init__(self, pkg, kind, name):
        self.pkg, self.kind, self.name, self.fields, self.constants = pkg, kind, name, [], []


def cpp_type_of(idl_type, where):
    """(C++ type, bound) of an IDL type."""
    t = idl_type.strip()
    if t in PRIMITIVES:
        return PRIMITIVES[t], 0
    m = re.fullmatch(r"string(?:\s*<\s*(\d+)\s*>)?", t)
    if m:
        return "std::string", int(m.group(1) or 0)
    m = re.fullmatch(r"sequence\s*<\s*(.+?)\s*(?:,\s*(\d+)\s*)?>", t)
    if m:
        inner, _ = cpp_type_of(m.group(1), where)
        return f"std::vector<{inner}>", int(m.group(2) or 0)
    m = re.fullmatch(r"(\w+)::(?:msg|srv|action)::dds_::(\w+)_", t)
    if m:
        return f"{m.group(1)}::{m.group(2)}", 0
    raise IdlError(f"{where}: type '{t}' is not one the generator knows")


def constant_name(idl_name):
    return "k" + "".join(part.capitalize() for part in idl_name.lower().split("_"))


def parse(path, structs, constants):
    text = open(path).read()
    pkg = kind = None
    in_struct = None
    const_owner = None
    for lineno, raw in enumerate(text.splitlines(), 1):
        where = f"{path}:{lineno}"
        code, _, comment = raw.partition("//")
        code, comment = code.strip(), comment.strip()
        if not code or code.startswith("#"):
            continue
        m = re.match(r"module\s+(\w+)\s*\{\s*module\s+(msg|srv|action)\s*\{\s*module\s+(\w+)\s*\{(.*)$", code)
        if m:
            pkg, kind = m.group(1), m.group(2)
            if m.group(3) != "dds_":
                cm = re.fullmatch(r"(\w+)_Constants", m.group(3))
                if not cm:
                    raise IdlError(f"{where}: module {m.group(3)} is neither dds_ nor NAME_Constants")
                const_owner = (pkg, cm.group(1))
            code = m.group(4).strip()
            if not code:
                continue
        if re.fullmatch(r"(\};\s*)+", code):
            if in_struct is not None:
                in_struct = None
            else:
                const_owner = None
            continue
        if const_owner:
            for cm in re.finditer(r"const\s+(\w+)\s+(\w+)\s*=\s*([^;]+);", code):
                cpp, _ = cpp_type_of(cm.group(1), where)
                constants.setdefault(const_owner, []).append((cpp, constant_name(cm.group(2)),
                                                              cm.group(3).strip(), comment))
            if "};" in code:
                const_owner = None
            continue
        m = re.match(r"@final\s+struct\s+(\w+)_\s*\{(.*)$", code)
        if m:
            if pkg is None:
                raise IdlError(f"{where}: struct outside a module")
            in_struct = Struct(pkg, kind, m.group(1))
            structs.append(in_struct)
            code = m.group(2).strip()
            if not code:
                continue
        if in_struct is None:
            raise IdlError(f"{where}: cannot read '{code}'")
        body, closes = code, False
        if body.endswith("};"):
            body, closes = body[:-2].strip(), True
        for decl in filter(None, (d.strip() for d in body.split(";"))):
            dm = re.fullmatch(r"(?:@default\s*\(\s*([^)]*?)\s*\)\s*)?(.+?)\s+(\w+)\s*(?:\[\s*(\d+)\s*\])?", decl)
            if not dm:
                raise IdlError(f"{where}: cannot read the field '{decl}'")
            cpp, bound = cpp_type_of(dm.group(2), where)
            in_struct.fields.append(Field(dm.group(3), cpp, bound, dm.group(1),
                                          comment if comment else "", int(dm.group(4)) if dm.group(4) else 0))
        if closes:
            in_struct = None


def field_line(f):
    cpp = f"std::array<{f.cpp_type}, {f.array}>" if f.array else f.cpp_type
    if f.default is not None:
        init = f" = {f.default}"
    elif f.array:
        init = "{}"
    elif f.cpp_type in PRIMITIVES.values():
        init = " = false" if f.cpp_type == "bool" else " = 0"
    else:
        init = ""
    notes = []
    if f.bound:
        notes.append(f"at most {f.bound}" + (" characters" if f.cpp_type == "std::string" else ""))
    if f.comment:
        notes.append(f.comment)
    tail = f"  // {'; '.join(notes)}" if notes else ""
    return f"  {cpp} {f.name}{init};{tail}"


def messages_hpp(structs, constants):
    out = ["// Generated by idl/gen_messages.py from idl/*.idl: do not edit. One plain C++ struct per IDL type,",
           "// named as in ROS 2 (`nav_msgs/msg/OccupancyGrid` is `dtrrt::msgs::nav_msgs::OccupancyGrid`).",
           "#pragma once", "", "#include <array>", "#include <cstdint>", "#include <string>", "#include <vector>",
           "", "namespace dtrrt::msgs {"]
    pkg = None
    for s in structs:
        if s.pkg != pkg:
            if pkg is not None:
                out.append(f"}}  // namespace {pkg}")
            pkg = s.pkg
            out += ["", f"namespace {pkg} {{"]
        out.append(f"struct {s.name} {{")
        for cpp, name, value, comment in constants.get((s.pkg, s.name), []):
            out.append(f"  static constexpr {cpp} {name} = {value};" + (f"  // {comment}" if comment else ""))
        out += [field_line(f) for f in s.fields]
        out += [f"  bool operator==(const {s.name}&) const = default;", "};"]
    if pkg is not None:
        out.append(f"}}  // namespace {pkg}")
    out += ["", "}  // namespace dtrrt::msgs", ""]
    return "\n".join(out)


def lists_hpp(structs):
    out = ["// Generated by idl/gen_messages.py from idl/*.idl: do not edit.",
           "// X(package, Type) for every message type, nested types before the types that hold them, and",
           "// F(field, bound) for the fields of each, in IDL order; bound is the IDL bound of a string or",
           "// sequence, 0 when none.", "#pragma once", "", "#define DTRRT_MESSAGE_TYPES(X) \\"]
    out += [f"  X({s.pkg}, {s.name}) \\" for s in structs]
    out += ["", ""]
    for s in structs:
        fields = " ".join(f"F({f.name}, {f.bound})" for f in s.fields)
        out.append(f"#define DTRRT_FIELDS_{s.pkg}_{s.name}(F) {fields}")
    out += ["", "// The DDS and ROS 2 names of each type (msg, srv or action: rosidl's module for it)."]
    for s in structs:
        out.append(f'#define DTRRT_DDS_NAME_{s.pkg}_{s.name} "{s.pkg}::{s.kind}::dds_::{s.name}_"')
        out.append(f'#define DTRRT_ROS_NAME_{s.pkg}_{s.name} "{s.pkg}/{s.kind}/{s.name}"')
    out.append("")
    return "\n".join(out)


def headers(stems, suffixes, structs, names):
    """The vendor's generated headers, one per IDL file, and per type the names `names(s)` gives."""
    out = ["// Generated by idl/gen_messages.py: the vendor's generated headers, one per IDL file, and the",
           "// vendor's name of the generated type of each message.", "#pragma once"]
    for stem in stems:
        out += [f'#include "{stem}{suffix}.h"' for suffix in suffixes]
    out.append("")
    for s in structs:
        out += [f"#define {macro}_{s.pkg}_{s.name} {value}" for macro, value in names(s)]
    out.append("")
    return "\n".join(out)


def cyclone_names(s):
    c = f"{s.pkg}_{s.kind}_dds__{s.name}_"
    return [("DTRRT_C_NAME", c), ("DTRRT_C_DESC", f"{c}_desc")]


def fast_names(s):
    f = f"::{s.pkg}::{s.kind}::dds_::{s.name}_"
    return [("DTRRT_F_NAME", f), ("DTRRT_F_PUBSUB", f"{f}PubSubType")]


def write_if_changed(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if os.path.exists(path) and open(path).read() == text:
        return
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    out_dir, files = argv[1], argv[2:]
    structs, constants = [], {}
    try:
        for path in files:
            parse(path, structs, constants)
        known = {(s.pkg, s.name) for s in structs}
        for owner in constants:
            if owner not in known:
                raise IdlError(f"constants for {owner[0]}/{owner[1]}, which has no struct")
    except (IdlError, OSError) as e:
        sys.stderr.write(f"gen_messages.py: {e}\n")
        return 1
    base = os.path.join(out_dir, "dtrrt", "transport")
    stems = [os.path.splitext(os.path.basename(p))[0] for p in files]
    write_if_changed(os.path.join(base, "messages.hpp"), messages_hpp(structs, constants))
    write_if_changed(os.path.join(base, "message_lists.hpp"), lists_hpp(structs))
    write_if_changed(os.path.join(base, "idl_headers_cyclonedds.h"), headers(stems, [""], structs, cyclone_names))
    write_if_changed(os.path.join(base, "idl_headers_fastdds.h"), headers(stems, ["", "PubSubTypes"], structs, fast_names))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

#!/usr/bin/env python3
"""Checks a ROS 2 bag against rosbag2's sqlite3 storage format, read from rosbag2's sources
(rosbag2_storage_sqlite3 SqliteStorage: schema version 4; rosbag2_storage BagMetadata and its
YAML: metadata version 9, ROS 2 Jazzy and later), independently of the C++ that wrote it:

  check_rosbag2.py BAG [--expect-topic NAME=TYPE ...] [--min-messages N] [--idlc IDLC]

- metadata.yaml: rosbag2_bagfile_information with exactly rosbag2's keys (version 9,
  storage_identifier sqlite3, duration.nanoseconds, starting_time.nanoseconds_since_epoch,
  message_count, topics_with_message_count [{topic_metadata {name, type, serialization_format,
  offered_qos_profiles [QoS maps], type_description_hash}, message_count}], compression_format,
  compression_mode, relative_file_paths, files [{path, starting_time, duration, message_count}],
  custom_data, ros_distro); its counts and times equal the .db3's;
- each .db3: tables schema, metadata, topics, message_definitions, messages with rosbag2's
  columns, the timestamp index, schema_version 4, the metadata row equal to metadata.yaml;
  topics as metadata.yaml lists them; every message of a known topic, its data CDR with an
  encapsulation header (00 00 / 00 01: plain CDR big / little endian, options 00 00);
- message_definitions (rosbag2's docs/message_definition_encoding.md): exactly one row per
  topic type, encoding ros2idl, the complete definition (every file after a line of 80 '=' and
  "IDL: pkg/msg/Type", the type's own first, every #include present once), the REP 2011 hash
  (RIHS01_ and 64 hex digits) equal to its topics' type_description_hash in the .db3 and in
  metadata.yaml; with --idlc, each definition's files, in dependency order, compile with Eclipse
  Cyclone DDS's IDL compiler (an IDL parser independent of the one that wrote them).
Prints one line per topic, then PASS, or a FAIL line per problem (exit 1).
"""
import argparse
import os
import re
import sqlite3
import subprocess
import sys
import tempfile

import yaml

TOP_KEYS = ["version", "storage_identifier", "duration", "starting_time", "message_count",
            "topics_with_message_count", "compression_format", "compression_mode",
            "relative_file_paths", "files", "custom_data", "ros_distro"]
QOS_KEYS = {"history", "depth", "reliability", "durability", "deadline", "lifespan", "liveliness",
            "liveliness_lease_duration", "avoid_ros_namespace_conventions"}
TABLES = {
    "schema": [("schema_version", "INTEGER", 0, 1), ("ros_distro", "TEXT", 1, 0)],
    "metadata": [("id", "INTEGER", 0, 1), ("metadata_version", "INTEGER", 1, 0), ("metadata", "TEXT", 1, 0)],
    "topics": [("id", "INTEGER", 0, 1), ("name", "TEXT", 1, 0), ("type", "TEXT", 1, 0),
               ("serialization_format", "TEXT", 1, 0), ("offered_qos_profiles", "TEXT", 1, 0),
               ("type_description_hash", "TEXT", 1, 0)],
    "message_definitions": [("id", "INTEGER", 0, 1), ("topic_type", "TEXT", 1, 0), ("encoding", "TEXT", 1, 0),
                            ("encoded_message_definition", "TEXT", 1, 0), ("type_description_hash", "TEXT", 1, 0)],
    "messages": [("id", "INTEGER", 0, 1), ("topic_id", "INTEGER", 1, 0), ("timestamp", "INTEGER", 1, 0),
                 ("data", "BLOB", 1, 0)],
}
ENUMS = {"history": {"keep_last", "keep_all", "system_default"},
         "reliability": {"reliable", "best_effort", "system_default"},
         "durability": {"volatile", "transient_local", "system_default"},
         "liveliness": {"automatic", "manual_by_topic", "system_default"}}

fails = []


def fail(msg):
    fails.append(msg)


def check_qos(where, profiles):
    if not isinstance(profiles, list) or not profiles:
        fail(f"{where}: offered_qos_profiles is not a non-empty list")
        return
    for q in profiles:
        if set(q) != QOS_KEYS:
            fail(f"{where}: QoS keys {sorted(q)} are not rosbag2's {sorted(QOS_KEYS)}")
            continue
        for k, allowed in ENUMS.items():
            if q[k] not in allowed:
                fail(f"{where}: QoS {k} '{q[k]}' is not one of {sorted(allowed)}")
        for k in ("deadline", "lifespan", "liveliness_lease_duration"):
            if set(q[k]) != {"sec", "nsec"} or not all(isinstance(v, int) for v in q[k].values()):
                fail(f"{where}: QoS {k} {q[k]} is not {{sec, nsec}}")
        if not isinstance(q["depth"], int) or q["depth"] < 0:
            fail(f"{where}: QoS depth {q['depth']}")


IDL_DELIMITER = re.compile(r"^={80}\nIDL: ([a-z0-9_]+/msg/[A-Za-z0-9_]+)\n", re.M)
INCLUDE = re.compile(r'^#include\s+[<"]([a-zA-Z0-9_/]+)\.idl[>"]', re.M)
RIHS01 = re.compile(r"RIHS01_[0-9a-f]{64}")


def ros2idl_files(where, text):
    """The files of a ros2idl definition as [(type, text)], or None after a FAIL."""
    parts = IDL_DELIMITER.split(text)
    if parts[0] != "":
        fail(f"{where}: the definition does not start with a delimiter line of 80 '=' and 'IDL: <type>'")
        return None
    return list(zip(parts[1::2], parts[2::2]))


def check_definition(where, topic_type, text, idlc):
    files = ros2idl_files(where, text)
    if files is None:
        return
    names = [n for n, _ in files]
    if names[0] != topic_type:
        fail(f"{where}: its first file is {names[0]}, not the type's own")
    if len(set(names)) != len(names):
        fail(f"{where}: a file twice in {names}")
    deps = {n: set(INCLUDE.findall(t)) for n, t in files}
    for n, d in deps.items():
        for missing in sorted(d - set(names)):
            fail(f"{where}: {n} includes {missing}, which the definition lacks")
        if re.search(r"^\s*#(?!include)", files[names.index(n)][1], re.M):
            fail(f"{where}: {n} holds a preprocessor line other than #include")
    if idlc and not any(f.startswith(where) for f in fails):
        # One file, dependencies first, #include lines dropped: every type it uses must be in it.
        order, done = [], set()

        def visit(n):
            if n in done or n not in deps:
                return
            done.add(n)
            for d in sorted(deps[n]):
                visit(d)
            order.append(n)
        visit(topic_type)
        for n in names:
            visit(n)
        body = "".join(INCLUDE.sub("", dict(files)[n]) for n in order)
        with tempfile.TemporaryDirectory() as tmp:
            idl = os.path.join(tmp, topic_type.replace("/", "_") + ".idl")
            with open(idl, "w") as f:
                f.write(body)
            # Case-sensitive, as ROS 2 names are (a member "detections" of type Detections).
            r = subprocess.run([idlc, "-f", "case-sensitive", "-o", tmp, idl], capture_output=True, text=True)
            if r.returncode != 0:
                fail(f"{where}: idlc refuses the definition: {(r.stderr or r.stdout).strip()[:300]}")


def check_definitions(f, db, topics_meta, idlc):
    rows = list(db.execute(
        "SELECT topic_type, encoding, encoded_message_definition, type_description_hash FROM message_definitions ORDER BY id"))
    types = {tm["type"] for tm, _ in topics_meta.values()}
    seen = [r[0] for r in rows]
    if sorted(seen) != sorted(types):
        fail(f"{f}: message_definitions rows for {sorted(seen)}, the topics' types are {sorted(types)} (one row each)")
    topic_hash = {typ: h for typ, h in db.execute("SELECT type, type_description_hash FROM topics")}
    for typ, enc, text, h in rows:
        where = f"{f}: message_definitions {typ}"
        if enc != "ros2idl":
            fail(f"{where}: encoding '{enc}', expected ros2idl")
            continue
        if not RIHS01.fullmatch(h):
            fail(f"{where}: type_description_hash '{h}' is not RIHS01_ and 64 hex digits")
        if typ in topic_hash and topic_hash[typ] != h:
            fail(f"{where}: hash {h} but its topics say '{topic_hash[typ]}'")
        check_definition(where, typ, text, idlc)
    return len(rows)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bag")
    ap.add_argument("--expect-topic", action="append", default=[], help="NAME=TYPE that must be in the bag")
    ap.add_argument("--min-messages", type=int, default=1, help="messages each expected topic must have")
    ap.add_argument("--idlc", help="Cyclone DDS's idlc: compile every message definition with it")
    a = ap.parse_args()

    meta_path = os.path.join(a.bag, "metadata.yaml")
    doc = yaml.safe_load(open(meta_path))
    if list(doc) != ["rosbag2_bagfile_information"]:
        fail(f"{meta_path}: top level {list(doc)}, expected [rosbag2_bagfile_information]")
    m = doc.get("rosbag2_bagfile_information", {})
    if list(m) != TOP_KEYS:
        fail(f"metadata keys {list(m)} are not rosbag2's (version 9) {TOP_KEYS}")
    if m.get("version") != 9:
        fail(f"metadata version {m.get('version')}, expected 9")
    if m.get("storage_identifier") != "sqlite3":
        fail(f"storage_identifier {m.get('storage_identifier')}")
    if m.get("compression_format") != "" or m.get("compression_mode") != "":
        fail("compression fields are not empty")
    if not isinstance(m.get("custom_data"), dict):
        fail("custom_data is not a map")
    topics_meta = {}
    for t in m.get("topics_with_message_count", []):
        tm = t["topic_metadata"]
        if set(tm) != {"name", "type", "serialization_format", "offered_qos_profiles", "type_description_hash"}:
            fail(f"topic_metadata keys {sorted(tm)}")
        if not re.fullmatch(r"(/[a-z0-9_]+)+", tm["name"]):
            fail(f"topic name '{tm['name']}' is not a ROS 2 name")
        if not re.fullmatch(r"[a-z0-9_]+/msg/[A-Z][A-Za-z0-9]*", tm["type"]):
            fail(f"{tm['name']}: type '{tm['type']}' is not a ROS 2 type name (pkg/msg/Type)")
        if tm["serialization_format"] != "cdr":
            fail(f"{tm['name']}: serialization_format {tm['serialization_format']}")
        check_qos(tm["name"], tm["offered_qos_profiles"])
        topics_meta[tm["name"]] = (tm, t["message_count"])

    files = m.get("relative_file_paths", [])
    if [f.get("path") for f in m.get("files", [])] != files:
        fail(f"files {m.get('files')} do not list relative_file_paths {files}")
    total = 0
    definitions = 0
    t_min, t_max = None, None
    counts = {}
    for f in files:
        path = os.path.join(a.bag, f)
        if not f.endswith(".db3") or not os.path.exists(path):
            fail(f"{path}: missing or not a .db3")
            continue
        db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        tables = {r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        if tables != set(TABLES):
            fail(f"{f}: tables {sorted(tables)}, rosbag2 schema 4 has {sorted(TABLES)}")
        for name, cols in TABLES.items():
            got = [(r[1], r[2], r[3], r[5]) for r in db.execute(f"PRAGMA table_info({name})")]
            if got != cols:
                fail(f"{f}: table {name} columns {got}, rosbag2's {cols}")
        idx = [r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type='index' AND tbl_name='messages'")]
        if "timestamp_idx" not in idx:
            fail(f"{f}: no timestamp_idx on messages")
        schema = list(db.execute("SELECT schema_version FROM schema"))
        if schema != [(4,)]:
            fail(f"{f}: schema {schema}, expected [(4,)]")
        rows = list(db.execute("SELECT metadata_version, metadata FROM metadata ORDER BY id"))
        if not rows or rows[-1][0] != 9 or yaml.safe_load(rows[-1][1]) != m:
            fail(f"{f}: the metadata table's last row is not metadata.yaml's (version 9)")
        ids = {}
        for tid, name, typ, fmt, qos, h in db.execute(
                "SELECT id, name, type, serialization_format, offered_qos_profiles, type_description_hash FROM topics"):
            ids[tid] = name
            if name not in topics_meta:
                fail(f"{f}: topic {name} is not in metadata.yaml")
                continue
            tm = topics_meta[name][0]
            if (typ, fmt, h) != (tm["type"], tm["serialization_format"], tm["type_description_hash"]):
                fail(f"{f}: topic {name}: {typ} {fmt} '{h}' differs from metadata.yaml")
            if yaml.safe_load(qos) != tm["offered_qos_profiles"]:
                fail(f"{f}: topic {name}: offered_qos_profiles differ from metadata.yaml")
        definitions = check_definitions(f, db, topics_meta, a.idlc)
        for tid, ts, data in db.execute("SELECT topic_id, timestamp, data FROM messages ORDER BY id"):
            if tid not in ids:
                fail(f"{f}: a message of unknown topic id {tid}")
                continue
            if not isinstance(ts, int) or not isinstance(data, bytes):
                fail(f"{f}: a message of {ids[tid]} with timestamp {type(ts)} data {type(data)}")
                continue
            if len(data) < 4 or data[0] != 0 or data[1] not in (0, 1) or data[2:4] != b"\0\0":
                fail(f"{f}: a message of {ids[tid]} has no plain CDR encapsulation header: {data[:4].hex()}")
            counts[ids[tid]] = counts.get(ids[tid], 0) + 1
            total += 1
            t_min = ts if t_min is None else min(t_min, ts)
            t_max = ts if t_max is None else max(t_max, ts)
        db.close()

    if m.get("message_count") != total:
        fail(f"message_count {m.get('message_count')}, the .db3 holds {total}")
    if total and (m["starting_time"]["nanoseconds_since_epoch"] != t_min or m["duration"]["nanoseconds"] != t_max - t_min):
        fail(f"starting_time/duration {m['starting_time']}/{m['duration']}, the messages span {t_min}..{t_max}")
    for name, (tm, n) in sorted(topics_meta.items()):
        print(f"bag topic {name} {tm['type']} messages {n}")
        if counts.get(name, 0) != n:
            fail(f"{name}: metadata.yaml says {n} messages, the .db3 holds {counts.get(name, 0)}")
    for e in a.expect_topic:
        name, typ = e.split("=", 1)
        if name not in topics_meta:
            fail(f"expected topic {name} is not in the bag")
        elif topics_meta[name][0]["type"] != typ:
            fail(f"{name}: type {topics_meta[name][0]['type']}, expected {typ}")
        elif counts.get(name, 0) < a.min_messages:
            fail(f"{name}: {counts.get(name, 0)} messages, expected >= {a.min_messages}")
    print(f"bag {a.bag}: {total} messages, {len(topics_meta)} topics, {definitions} message definitions"
          f"{' (each compiled by idlc)' if a.idlc else ''}")
    for f in fails:
        print("FAIL", f)
    print("PASS" if not fails else "FAIL")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env -S /usr/bin/python3
"""Read a recording of `btit plan --record` (docs/RECORDING.md) in Python.

Usage:
    /usr/bin/python3 analysis/recording.py RECORDING [--json]

Prints a summary of the recording: planner, problem, event counts by type, batches, the first
meeting that made an incumbent and every incumbent (step, time, cost). --json prints it as JSON.

As a module: read(path) -> Recording, whose .header is the header (a dict) and .events() yields
each event as a tuple (step, type name, fields dict), step counting from 1 as the page does.
This decoder is written from docs/RECORDING.md alone, independently of btit's C++ reader (the
browser test checks the page against it). Exit status 2 on a file that is not a recording.
"""

import argparse
import gzip
import json
import struct
import sys

MAGIC = b"BTITREC\n"
VERSION = 1
NO_VERTEX = 0xFFFFFFFF
NAMES = {1: "vertex", 2: "batch", 3: "pruned", 4: "search-start", 5: "tree-clear", 6: "expand",
         7: "edge", 8: "reach", 9: "detach", 10: "meet", 11: "incumbent", 12: "check-before",
         13: "check-after", 14: "search-end"}


class RecordingError(Exception):
    """A file that is not a recording of this version, or a damaged one."""


class Recording:
    """The header and the event stream of one recording."""

    def __init__(self, data, source):
        self.source = source
        if data[:2] == b"\x1f\x8b":
            try:
                data = gzip.decompress(data)
            except (OSError, EOFError) as e:
                raise RecordingError("%s: gzip stream damaged (%s)" % (source, e))
        if data[:8] != MAGIC:
            raise RecordingError("%s: not a btit recording" % source)
        version, length = struct.unpack_from("<II", data, 8)
        if version != VERSION:
            raise RecordingError("%s: version %d (this reader reads %d)" % (source, version,
                                                                          VERSION))
        self.header = json.loads(data[16:16 + length].decode("utf-8"))
        self.data = data
        self.start = 16 + length
        self.strings = self.header["strings"]

    def events(self):
        """Yields (step, name, fields) for every event, step 1 first."""
        d, at, step = self.data, self.start, 0
        while at < len(d):
            code = d[at]
            at += 1
            step += 1
            f = {}
            if code == 1:
                f["id"], n = struct.unpack_from("<IH", d, at)
                f["state"] = list(struct.unpack_from("<%dd" % n, d, at + 6))
                at += 6 + 8 * n
            elif code == 2:
                f["batch"], f["time"], f["cost"], f["radius"], f["k"] = struct.unpack_from(
                    "<IdddI", d, at)
                at += 32
            elif code == 3:
                (f["id"],) = struct.unpack_from("<I", d, at)
                at += 4
            elif code == 4:
                (f["cost"],) = struct.unpack_from("<d", d, at)
                at += 8
            elif code == 5:
                f["side"] = d[at] & 1
                at += 1
            elif code == 6:
                flags, f["vertex"], f["g"], f["key"] = struct.unpack_from("<BIdd", d, at)
                f["side"] = flags & 1
                at += 21
            elif code == 7:
                flags, f["tail"], f["head"] = struct.unpack_from("<BII", d, at)
                f["side"], f["valid"] = flags & 1, bool(flags & 2)
                at += 9
            elif code == 8:
                flags, f["vertex"], f["parent"], f["g"] = struct.unpack_from("<BIId", d, at)
                f["side"] = flags & 1
                at += 17
            elif code == 9:
                flags, f["vertex"] = struct.unpack_from("<BI", d, at)
                f["side"] = flags & 1
                at += 5
            elif code == 10:
                flags, f["from"], f["vertex"], f["cost"] = struct.unpack_from("<BIId", d, at)
                f["side"], f["improving"] = flags & 1, bool(flags & 2)
                at += 17
            elif code == 11:
                f["cost"], f["time"], n = struct.unpack_from("<ddI", d, at)
                f["path"] = list(struct.unpack_from("<%dI" % n, d, at + 20))
                at += 20 + 4 * n
            elif code in (12, 13):
                flags = d[at]
                at += 1
                f["side"], f["stopped"] = flags & 1, bool(flags & 2)
                if code == 12:
                    f["top"] = list(struct.unpack_from("<II", d, at))
                    f["top_key"] = list(struct.unpack_from("<dd", d, at + 8))
                    at += 24
                (f["cost"],) = struct.unpack_from("<d", d, at)
                at += 8
                if f["stopped"]:
                    (index,) = struct.unpack_from("<H", d, at)
                    f["stop"] = self.strings[index]
                    at += 2
                n = d[at]
                at += 1
                f["values"] = {}
                for _ in range(n):
                    index, value = struct.unpack_from("<Hd", d, at)
                    f["values"][self.strings[index]] = value
                    at += 10
            elif code == 14:
                (index,) = struct.unpack_from("<H", d, at)
                f["reason"] = self.strings[index]
                at += 2
            else:
                raise RecordingError("%s: unknown event code %d at step %d" % (self.source, code,
                                                                               step))
            if at > len(d):
                raise RecordingError("%s: step %d cut short" % (self.source, step))
            yield step, NAMES[code], f
        if step != self.header["events"]:
            raise RecordingError("%s: %d events, the header says %d" % (self.source, step,
                                                                       self.header["events"]))


def read(path):
    """The recording in the file path (gzip-compressed or not)."""
    try:
        with open(path, "rb") as stream:
            data = stream.read()
    except OSError as e:
        raise RecordingError("%s: cannot read (%s)" % (path, e))
    return Recording(data, path)


def summary(recording):
    """Counts, batches, the first meeting and the incumbents, as a dict."""
    counts, incumbents, first_meeting, batches = {}, [], None, 0
    previous = None
    for step, name, f in recording.events():
        counts[name] = counts.get(name, 0) + 1
        if name == "incumbent":
            incumbents.append({"step": step, "time": f["time"], "cost": f["cost"],
                               "vertices": len(f["path"])})
        elif (name == "meet" and f["improving"] and previous == "incumbent"
              and first_meeting is None):
            # The first improving meeting that made an incumbent: its event follows the
            # incumbent's (a meeting a lazy check rejected does not).
            first_meeting = {"step": step, "cost": f["cost"]}
        elif name == "batch":
            batches += 1
        previous = name
    h = recording.header
    return {"planner": h.get("planner"), "system": h["problem"].get("system"),
            "recorded_as": h.get("recorded_as"), "events": h["events"],
            "vertices": h["vertices"], "batches": batches, "counts": counts,
            "first_meeting": first_meeting, "incumbents": incumbents,
            "truncated": h.get("truncated", False)}


def main(argv=None):
    ap = argparse.ArgumentParser(description="Summarise a recording of btit plan --record.")
    ap.add_argument("recording")
    ap.add_argument("--json", action="store_true", help="print the summary as JSON")
    args = ap.parse_args(argv)
    try:
        s = summary(read(args.recording))
    except (RecordingError, KeyError, ValueError, struct.error) as e:
        print("recording.py: error: %s" % e, file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(s, indent=1))
        return 0
    print("%s on %s (%s): %d events, %d vertices, %d batches%s" % (
        s["planner"], s["system"], s["recorded_as"], s["events"], s["vertices"], s["batches"],
        ", TRUNCATED" if s["truncated"] else ""))
    print("events: " + ", ".join("%s %d" % kv for kv in sorted(s["counts"].items())))
    if s["first_meeting"]:
        print("first meeting: step %d, cost %g" % (s["first_meeting"]["step"],
                                                   s["first_meeting"]["cost"]))
    for inc in s["incumbents"]:
        print("incumbent: step %d, %.6f s, cost %g (%d vertices)" % (
            inc["step"], inc["time"], inc["cost"], inc["vertices"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())

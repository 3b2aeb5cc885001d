"""Reading the trial records of `btit run`: one reader for every analysis tool.

A results directory holds descriptor.json and trials.jsonl (or, committed under paper/results,
trials.jsonl.gz), one JSON object a line (experiments/README.md lists the fields). Every tool
reads it here, and every record is checked as btit itself checks it (resume, merge,
export-ompl): against experiments/trial_record.schema.json, the same file btit compiles in, and
against the experiment of descriptor.json (a label of its configurations with its planner, a
trial in range, the experiment's time limit), with no trial twice. A bad record raises TrialsError
with the message btit prints for it ("r/trials.jsonl:7: status: must be one of solved,
unsolved, crashed, overran, got \"done\""); each command-line tool prints it after its own name
and exits with status 2 (EXIT_BAD_INPUT), as btit's commands do. A last line without its
newline is a record whose write was cut short (a run killed mid-write): it is left out, as btit
leaves it out.

Files are read only when they are regular files, opened without blocking (a FIFO, a device
or a directory is refused, not read forever), and every operating-system error becomes a
TrialsError naming the path and the reason. Outputs go through write_output: refused when
they would replace an input, written to a temporary file beside the target and renamed.
"""

import contextlib
import gzip
import json
import math
import os
import stat
import tempfile

EXIT_BAD_INPUT = 2

# The limits btit applies (common/Files.h, common/JsonFile.h, experiments/runner/TrialRecord.h).
MAX_JSON_DEPTH = 64
MAX_INPUT_BYTES = 256 << 20
MAX_RECORD_BYTES = 64 << 20
# The files of a results directory, which no output may replace
# (experiments/runner/ResultsDirectory.cpp, isResultsFileName).
RESULTS_FILES = ("descriptor.json", "version.json", "trials.jsonl", "trials.jsonl.gz",
                 "machine.json", ".btit-lock", "trials.jsonl.torn")
SCHEMA_PATH = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "experiments",
                           "trial_record.schema.json")


class TrialsError(ValueError):
    """Bad input: the message names the file (and line), the field and the value."""


def _kind(mode):
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode):
        return "a character device"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def open_input(path, what="cannot read the file"):
    """A regular file opened for reading in binary; TrialsError "PATH: WHAT: reason" for a
    missing or unreachable path or one that is not a regular file (checked before opening, and
    the open does not block, so a FIFO put in its place cannot hang it)."""
    try:
        before = os.stat(path)
        if not stat.S_ISREG(before.st_mode):
            raise TrialsError(f"{path}: {what}: it is {_kind(before.st_mode)}, not a regular file")
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC | os.O_NOCTTY)
    except OSError as error:
        raise TrialsError(f"{path}: {what}: {error.strerror}") from None
    try:
        opened = os.fstat(fd)
        if not stat.S_ISREG(opened.st_mode):
            raise TrialsError(f"{path}: {what}: it is {_kind(opened.st_mode)}, not a regular file")
        os.set_blocking(fd, True)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def read_bytes(path, what="cannot read the file", limit=MAX_INPUT_BYTES):
    """The whole regular file at path (open_input), at most limit bytes."""
    with open_input(path, what) as stream:
        try:
            data = stream.read(limit + 1)
        except OSError as error:
            raise TrialsError(f"{path}: {what}: read error: {error.strerror}") from None
    if len(data) > limit:
        raise TrialsError(f"{path}: {what}: larger than {limit} bytes, the most btit reads")
    return data


def shown(value, limit=80):
    """A JSON value as btit's messages show it (compact, keys sorted, cut to limit unless it is
    None)."""
    text = json.dumps(value, ensure_ascii=False, separators=(",", ":"), sort_keys=True,
                      allow_nan=False, default=str)
    return text if limit is None or len(text) <= limit else text[:limit - 3] + "..."


class _Duplicate(Exception):
    pass


def _refuse_constant(name):
    raise ValueError(f"invalid literal {name}")


def _float(text):
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"number overflow parsing '{text}'")
    return value


def _int(text):
    value = int(text)
    # nlohmann (btit) reads an integer beyond 64 bits as a double.
    return value if -(1 << 63) <= value < (1 << 64) else _float(text)


def _no_duplicates(pairs):
    keys = set()
    for key, _ in pairs:
        if key in keys:
            raise _Duplicate()
        keys.add(key)
    return dict(pairs)


def _first_duplicate(text):
    """The field path of the first key repeated in an object, in text order (as btit finds it
    while parsing): every object's pairs are kept in order and walked."""
    tree = json.loads(text, object_pairs_hook=lambda pairs: ("object", pairs),
                      parse_float=_float, parse_int=_int, parse_constant=_refuse_constant)

    def walk(node, path):
        if isinstance(node, tuple):
            seen = set()
            for key, value in node[1]:
                field = key if not path else path + "." + key
                if key in seen:
                    return field, key
                seen.add(key)
                found = walk(value, field)
                if found:
                    return found
        elif isinstance(node, list):
            for index, value in enumerate(node):
                found = walk(value, f"{path}[{index}]")
                if found:
                    return found
        return None

    return walk(tree, "")


def _depth(value):
    deepest, stack = 0, [(value, 1)]
    while stack:
        node, depth = stack.pop()
        if isinstance(node, (dict, list)):
            deepest = max(deepest, depth)
            stack.extend((child, depth + 1) for child in
                         (node.values() if isinstance(node, dict) else node))
    return deepest


def parse_json(text, source, malformed="malformed JSON"):
    """Strict JSON as btit reads it: no key twice in an object, at most MAX_JSON_DEPTH levels,
    no NaN or Infinity, no number beyond a double. TrialsError "SOURCE[: FIELD]: MALFORMED: ..."."""
    try:
        value = json.loads(text, object_pairs_hook=_no_duplicates, parse_float=_float,
                           parse_int=_int, parse_constant=_refuse_constant)
    except _Duplicate:
        field, key = _first_duplicate(text)
        raise TrialsError(f"{source}: {field}: {malformed}: duplicate key \"{key}\" "
                          "(each key may appear once in an object)") from None
    except RecursionError:
        raise TrialsError(f"{source}: {malformed}: nested deeper than {MAX_JSON_DEPTH} "
                          "levels") from None
    except ValueError as error:  # json.JSONDecodeError is one
        raise TrialsError(f"{source}: {malformed}: {error}") from None
    if _depth(value) > MAX_JSON_DEPTH:
        raise TrialsError(f"{source}: {malformed}: nested deeper than {MAX_JSON_DEPTH} levels")
    return value


def read_json(path, what="cannot read the file", malformed="malformed JSON"):
    """The JSON file at path, a regular file, parsed strictly (parse_json)."""
    data = read_bytes(path, what)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise TrialsError(f"{path}: {malformed}: not UTF-8 ({error})") from None
    return parse_json(text, path, malformed)


# --- The schema, the experiment, the checks (experiments/runner/TrialRecord.cpp) ---

_SCHEMA = None


def schema():
    """The record schema of experiments/trial_record.schema.json, its fields in file order."""
    global _SCHEMA
    if _SCHEMA is None:
        _SCHEMA = read_json(SCHEMA_PATH, "cannot read btit's trial record schema")["record"]
    return _SCHEMA


_TYPE_NAMES = {"integer": "an integer", "number": "a number", "string": "a string",
               "boolean": "true or false", "null": "null", "object": "an object",
               "array": "an array"}


def _has_type(value, kind):
    if kind == "integer":
        return isinstance(value, int) and not isinstance(value, bool)
    if kind == "number":
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if kind == "string":
        return isinstance(value, str)
    if kind == "boolean":
        return isinstance(value, bool)
    if kind == "null":
        return value is None
    if kind == "object":
        return isinstance(value, dict)
    return kind == "array" and isinstance(value, list)


def _join(field, key):
    return key if not field else field + "." + key


def _fail(source, field, complaint):
    raise TrialsError(f"{source}: {field}: {complaint}" if field else f"{source}: {complaint}")


def _check_value(spec, value, field, source):
    types = spec["type"] if isinstance(spec["type"], list) else [spec["type"]]
    if not any(_has_type(value, kind) for kind in types):
        _fail(source, field,
              f"must be {' or '.join(_TYPE_NAMES[k] for k in types)}, got {shown(value)}")
    if _has_type(value, "number"):
        if "minimum" in spec and value < spec["minimum"]:
            _fail(source, field, f"must be at least {shown(spec['minimum'])}, got {shown(value)}")
        if "maximum" in spec and value > spec["maximum"]:
            _fail(source, field, f"must be at most {shown(spec['maximum'])}, got {shown(value)}")
    if "enum" in spec and isinstance(value, str) and value not in spec["enum"]:
        _fail(source, field, f"must be one of {', '.join(spec['enum'])}, got {shown(value)}")
    if isinstance(value, dict) and "fields" in spec:
        _check_object(spec["fields"], value, field, source)
    if isinstance(value, dict) and "values" in spec:
        for key in sorted(value):
            _check_value(spec["values"], value[key], _join(field, key), source)
    if isinstance(value, list) and "items" in spec:
        for index, item in enumerate(value):
            _check_value(spec["items"], item, f"{field}[{index}]", source)


def _check_object(fields, value, field, source):
    for key, spec in fields.items():
        if key not in value:
            if spec.get("required", True):
                _fail(source, _join(field, key), "required field is missing")
            continue
        _check_value(spec, value[key], _join(field, key), source)
    for key in sorted(value):
        if key not in fields:
            _fail(source, _join(field, key), f"unknown field (known: {', '.join(fields)})")


class Experiment:
    """What records are checked against: a results directory's descriptor.json."""

    def __init__(self, descriptor, source):
        def need(key, check, what):
            if key not in descriptor or not check(descriptor[key]):
                raise TrialsError(f"{source}: {key}: must be {what}, got "
                                  f"{shown(descriptor.get(key))}")
            return descriptor[key]

        if not isinstance(descriptor, dict):
            raise TrialsError(f"{source}: must be a JSON object, got {shown(descriptor)}")
        is_int = lambda v: isinstance(v, int) and not isinstance(v, bool)  # noqa: E731
        self.descriptor = descriptor
        self.trials = need("trials", lambda v: is_int(v) and v >= 1, "an integer >= 1")
        self.time = need("time", lambda v: _has_type(v, "number") and v > 0, "a positive number")
        self.seed = need("seed", lambda v: is_int(v) and 0 <= v <= 4294967295,
                         "an integer in [0, 4294967295]")
        planners = need("planners", lambda v: isinstance(v, list) and v, "a non-empty list")
        self.configs = []
        for index, config in enumerate(planners):
            if not (isinstance(config, dict) and isinstance(config.get("label"), str)
                    and isinstance(config.get("planner"), str)):
                raise TrialsError(f"{source}: planners[{index}]: must be an object with a string "
                                  f"label and planner, got {shown(config)}")
            self.configs.append((config["label"], config["planner"]))
        self.index = {label: k for k, (label, _) in enumerate(self.configs)}
        # A family sweep's worlds, in the order of problem.generated: trial t of a configuration
        # plans on world t mod len(worlds) (experiments/runner/Descriptor.h, unitOf).
        self.family, self.worlds = None, []
        problem = descriptor.get("problem")
        if isinstance(problem, dict) and "family" in problem:
            generated = problem.get("generated")
            if not isinstance(problem["family"], str) or not isinstance(generated, list) or \
                    not generated or not all(isinstance(e, dict) and _has_type(e.get("parameter"),
                                             "number") and is_int(e.get("seed"))
                                             for e in generated):
                raise TrialsError(f"{source}: problem.generated: must list the sweep's worlds "
                                  f"{{parameter, seed, ...}}, got {shown(generated)}")
            self.family = problem["family"]
            self.worlds = [{"family": self.family, "parameter": e["parameter"], "seed": e["seed"]}
                           for e in generated]
        self.trials_per_configuration = self.trials * max(1, len(self.worlds))

    def same_as(self, other):
        """The same experiment (descriptors equal but for name and problem_source)."""
        strip = lambda d: {k: v for k, v in d.items() if k not in ("name", "problem_source")}  # noqa
        return strip(self.descriptor) == strip(other.descriptor)


def experiment_of(directory):
    """The Experiment of a results directory's descriptor.json."""
    path = os.path.join(directory, "descriptor.json")
    if not os.path.lexists(path):
        raise TrialsError(f"{path}: missing: not a btit results directory")
    return Experiment(read_json(path, "cannot read the results directory's descriptor"), path)


def check_record(record, experiment, source):
    """Checks one record as btit does (schema, then its place in the experiment: a trial of a
    family sweep names the world its index plans on); returns its key (label, trial)."""
    if not isinstance(record, dict):
        _fail(source, "", f"a trial record must be a JSON object, got {shown(record)}")
    _check_object(schema(), record, "", source)
    label = record["label"]
    if label not in experiment.index:
        labels = ", ".join(name for name, _ in experiment.configs)
        _fail(source, "label",
              f"{shown(label)} is not a configuration of the experiment (labels: {labels})")
    planner = experiment.configs[experiment.index[label]][1]
    if record["planner"] != planner:
        _fail(source, "planner", f"configuration {shown(label)} runs \"{planner}\", got "
              f"{shown(record['planner'])}")
    trial = record["trial"]
    trials = experiment.trials_per_configuration
    if trial >= trials:
        _fail(source, "trial", f"the experiment has trials 0 to {trials - 1}, got {shown(trial)}")
    world = record.get("world")
    if not experiment.worlds and world is not None:
        _fail(source, "world", f"the experiment plans on one world, not a family's, got "
              f"{shown(world)}")
    if experiment.worlds:
        expected = experiment.worlds[trial % len(experiment.worlds)]
        if world is None:
            _fail(source, "world", f"trial {trial} of a family sweep is on world "
                  f"{shown(expected, limit=None)}: the record must say so")
        if world != expected:
            _fail(source, "world", f"trial {trial} is on world {shown(expected, limit=None)}, got "
                  f"{shown(world)}")
    # A record at another place or with another seed ran as another trial (btit refuses it too).
    ordinal, seed = trial_place(experiment, label, trial)
    if record["ordinal"] != ordinal:
        _fail(source, "ordinal", f"{trial_text((label, trial))} runs at ordinal {ordinal}, got "
              f"{shown(record['ordinal'])}")
    if record["seed"] != seed:
        _fail(source, "seed", f"{trial_text((label, trial))} runs with seed {seed}, got "
              f"{shown(record['seed'])}")
    if record["time_limit"] != experiment.time:
        _fail(source, "time_limit", f"the experiment's time per trial is "
              f"{shown(experiment.time)}, got {shown(record['time_limit'])}")
    return label, trial


def _fnv1a(value, data):
    for byte in data:
        value = ((value ^ byte) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return value


def derive_seed(base, label, trial):
    """The seed btit gives trial `trial` of configuration `label` of an experiment with seed
    `base` (experiments/runner/Seeds.cpp, deriveSeed: FNV-1a over the little-endian base, the
    label's length and bytes and the trial index, then splitmix64, mod 2^31 - 1, plus 1)."""
    value = _fnv1a(14695981039346656037, base.to_bytes(4, "little"))
    encoded = label.encode("utf-8")
    value = _fnv1a(value, len(encoded).to_bytes(8, "little"))
    value = _fnv1a(value, encoded)
    value = _fnv1a(value, (trial & 0xFFFFFFFFFFFFFFFF).to_bytes(8, "little"))
    mask = 0xFFFFFFFFFFFFFFFF
    value = (value + 0x9E3779B97F4A7C15) & mask
    value = ((value ^ (value >> 30)) * 0xBF58476D1CE4E5B9) & mask
    value = ((value ^ (value >> 27)) * 0x94D049BB133111EB) & mask
    value ^= value >> 31
    return value % 2147483647 + 1


def trial_place(experiment, label, trial):
    """(ordinal, seed) of a trial: trials interleave configurations, ordinal = trial x
    configurations + configuration (experiments/runner/TrialRecord.h, trialPlace)."""
    return (trial * len(experiment.configs) + experiment.index[label],
            derive_seed(experiment.seed, label, trial))


def trial_text(key):
    """"trial 3 of 'BIT*'", as btit's messages say it."""
    label, trial = key
    return f"trial {trial} of '{label}'"


# --- Results directories ---

def results_file(path):
    """The trials file of a results directory (trials.jsonl, else trials.jsonl.gz), or path
    itself when it names a file; TrialsError when there is none."""
    file = path
    if os.path.isdir(path):
        file = os.path.join(path, "trials.jsonl")
        if not os.path.lexists(file) and os.path.lexists(file + ".gz"):
            file += ".gz"
    if not os.path.lexists(file):
        raise TrialsError(f"{file}: no such results file")
    return file


def _lines(file):
    """(number, bytes) of each whole line of a trials file, plain or gzip; a last line without
    its newline (a write cut short) is left out."""
    raw = open_input(file, "cannot read the trial records")
    stream = raw
    try:
        if file.endswith(".gz"):
            stream = gzip.GzipFile(fileobj=raw)
        number, pending = 0, b""
        while True:
            chunk = stream.read(1 << 16)
            if not chunk:
                return
            pending += chunk
            while True:
                end = pending.find(b"\n")
                if end < 0:
                    break
                number += 1
                yield number, pending[:end]
                pending = pending[end + 1:]
            if len(pending) > MAX_RECORD_BYTES:
                raise TrialsError(f"{file}: cannot read the trial records: line {number + 1} is "
                                  f"longer than {MAX_RECORD_BYTES} bytes, the longest record "
                                  "btit reads")
    except (OSError, EOFError, gzip.BadGzipFile) as error:
        raise TrialsError(f"{file}: cannot read the trial records: "
                          f"{getattr(error, 'strerror', None) or error}") from None
    finally:
        stream.close()
        raw.close()  # a GzipFile leaves the file it reads open


def read_trials(path, required=None):
    """[(source, record)] of a results directory or of a trials file in one (its descriptor.json
    beside it), in file order: source is "FILE:LINE". Every record is checked (check_record),
    and no trial may appear twice. required is kept for callers: the schema requires more."""
    del required
    file = results_file(path)
    experiment = experiment_of(os.path.dirname(file) or ".")
    trials, lines = [], {}
    with contextlib.closing(_lines(file)) as numbered:
        return _checked(file, numbered, experiment, trials, lines)


def _checked(file, numbered, experiment, trials, lines):
    for number, line in numbered:
        source = f"{file}:{number}"
        if not line:
            raise TrialsError(f"{source}: malformed record: an empty line")
        try:
            text = line.decode("utf-8")
        except UnicodeDecodeError as error:
            raise TrialsError(f"{source}: malformed record: not UTF-8 ({error})") from None
        record = parse_json(text, source, "malformed record")
        key = check_record(record, experiment, source)
        if key in lines:
            raise TrialsError(f"{source}: {trial_text(key)} is recorded twice (also at line "
                              f"{lines[key]})")
        lines[key] = number
        trials.append((source, record))
    return trials


def records(paths, required=None):
    """The records alone of several results directories or trials files (shards of one
    experiment), in order; refused when they hold different experiments or a trial twice."""
    del required
    result, first, seen = [], None, {}
    for path in paths:
        file = results_file(path)
        experiment = experiment_of(os.path.dirname(file) or ".")
        if first is None:
            first = (path, experiment)
        elif not first[1].same_as(experiment):
            raise TrialsError(f"{path}: holds a different experiment than {first[0]}")
        for source, record in read_trials(path):
            key = check_record(record, experiment, source)
            if key in seen:
                raise TrialsError(f"{source}: {trial_text(key)} is also in {seen[key]}")
            seen[key] = source
            result.append(record)
    return result


# --- Outputs ---

def check_output(path, inputs=(), option="-o", folders=False):
    """Refuses (TrialsError) an output path that would replace an input (the same file as one
    of inputs, or a file of a results directory among them) or cannot be a regular file.
    folders: the caller creates a missing folder itself, so only an existing one is checked."""
    def same(a, b):
        try:
            return os.path.samefile(a, b)
        except OSError:
            return False

    for given in inputs:
        if same(path, given):
            raise TrialsError(f"{option}: '{path}' is the input '{given}': refusing to write "
                              "over it")
        if os.path.isdir(given) and os.path.basename(path) in RESULTS_FILES and \
                same(os.path.dirname(path) or ".", given):
            raise TrialsError(f"{option}: '{path}' is a file of the results directory '{given}': "
                              "refusing to write over it")
    try:
        mode = os.stat(path).st_mode
        if not stat.S_ISREG(mode):
            raise TrialsError(f"{path}: cannot write: it is {_kind(mode)}, not a regular file")
    except FileNotFoundError:
        pass
    except OSError as error:
        raise TrialsError(f"{path}: cannot write: {error.strerror}") from None
    folder = os.path.dirname(path) or "."
    if folders and not os.path.lexists(folder):
        return
    if not os.path.isdir(folder):
        raise TrialsError(f"{path}: cannot write: its folder '{folder}' does not exist")
    if not os.access(folder, os.W_OK):
        raise TrialsError(f"{path}: cannot write in '{folder}': permission denied or a read-only "
                          "file system")


def write_output(path, write, inputs=(), option="-o", binary=False):
    """Writes an output atomically: check_output, then write(stream) into a temporary file
    beside path, renamed over it. A failure (a full disk) leaves an existing file as it was."""
    check_output(path, inputs, option)
    folder = os.path.dirname(path) or "."
    suffix = os.path.splitext(path)[1]
    try:
        fd, temporary = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=suffix,
                                         dir=folder)
    except OSError as error:
        raise TrialsError(f"{path}: cannot write: {error.strerror}") from None
    try:
        with os.fdopen(fd, "wb" if binary else "w", **({} if binary else {"encoding": "utf-8"})) \
                as stream:
            write(stream)
            stream.flush()
            os.fsync(stream.fileno())
        os.chmod(temporary, 0o666 & ~_umask())
        os.replace(temporary, path)
    except OSError as error:
        _remove(temporary)
        raise TrialsError(f"{path}: cannot write: {error.strerror or error}") from None
    except BaseException:
        _remove(temporary)
        raise


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _remove(path):
    try:
        os.unlink(path)
    except OSError:
        pass


def write_text(path, text, inputs=(), option="-o"):
    """write_output of a text."""
    write_output(path, lambda stream: stream.write(text), inputs, option)



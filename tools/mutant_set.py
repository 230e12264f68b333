"""The planted bugs that ``tools/mutants.py`` runs: one plausible one-line bug each.

Each entry: an id, the file it is planted in (searched for under ``p2cfg/`` when the
file no longer holds the snippet), the exact snippet, its replacement, why a reviewer
would plant it, and the tests of its area.  Keep snippets short but unique.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Mutation:
    id: str
    file: str
    old: str
    new: str
    why: str
    tests: tuple[str, ...]


PROTO = ("tests/protocol", "tests/sim/test_protocol_sim.py", "tests/reliability/test_fuzz.py")
LINK = ("tests/protocol", "tests/api/test_attack_link.py", "tests/reliability/test_transports.py",
        "tests/robot/test_servers.py")
SIM = ("tests/sim",)
SIM_CAL = ("tests/sim", "tests/calibrate")
FILEIO = ("tests/fileio", "tests/reliability/test_write_matrix.py")
GUARD = ("tests/reliability/test_attack_guard.py", "tests/reliability/test_write_matrix.py",
         "tests/reliability/test_guard_rules.py")
YAML = ("tests/validation", "tests/editing")
EDIT = ("tests/editing",)
ARIA = ("tests/params/test_aria.py", "tests/params/test_review.py",
        "tests/params/test_review_e9d1daf_values.py", "tests/params/test_attack_values.py",
        "tests/params/test_structure.py", "tests/params/test_aria_golden.py")
PLOT = ("tests/params/test_plot.py", "tests/params/test_review_e9d1daf_values.py",
        "tests/params/test_plot_edges.py")
FLASH = ("tests/flash",)
PUSH = ("tests/robot/test_plan.py", "tests/robot/test_image.py", "tests/flash")
RENAME = ("tests/robot/test_name.py", "tests/robot/test_name_rules.py", "tests/flash")
FLEET = ("tests/fleet",)
CAL = ("tests/calibrate", "tests/api/test_calibrate_api.py")
VALID = ("tests/validation",)
CLI = ("tests/cli", "tests/validation")
API = ("tests/api",)
CMD = ("tests/command",)
ARGS = ("tests/api/test_attack_args.py", "tests/api/test_argument_rules.py", "tests/robot/test_cli_robot.py")
TEXT = ("tests/api/test_argument_rules.py", "tests/robot/test_cli_robot.py", "tests/editing")
MEMO = ("tests/test_memo.py",)


def m(id: str, file: str, old: str, new: str, why: str, tests: tuple[str, ...]) -> Mutation:
    return Mutation(id, file, old, new, why, tests)


MUTATIONS: list[Mutation] = [
    # ---------------------------------------------------------------- protocol
    m("proto-chk-odd-add", "p2cfg/protocol/framing.py", "        c ^= body[-1]",
      "        c = (c + body[-1]) & 0xFFFF", "odd last byte added instead of XOR-ed", PROTO),
    m("proto-chk-word-order", "p2cfg/protocol/framing.py",
      "c = (c + ((body[i] << 8) | body[i + 1])) & 0xFFFF",
      "c = (c + ((body[i + 1] << 8) | body[i])) & 0xFFFF", "little-endian checksum words", PROTO),
    m("proto-count-limit", "p2cfg/protocol/framing.py",
      "if count < MIN_COUNT or count > MAX_COUNT:", "if count < MIN_COUNT or count >= MAX_COUNT:",
      "the largest legal packet refused", PROTO),
    m("proto-resync-skip", "p2cfg/protocol/framing.py",
      '            del buf[:1]\n            return CorruptFrame("bad checksum", wire)',
      '            del buf[:total]\n            return CorruptFrame("bad checksum", wire)',
      "after a bad checksum the hunt resumes past the whole false frame", PROTO),
    m("proto-int-arg-order", "p2cfg/protocol/commands.py",
      "return head + bytes((ArgType.INT, arg & 0xFF, arg >> 8))",
      "return head + bytes((ArgType.INT, arg >> 8, arg & 0xFF))", "int argument sent big-endian", PROTO),
    m("proto-zero-negative", "p2cfg/protocol/commands.py", "        if arg >= 0:\n            return head",
      "        if arg > 0:\n            return head", "0 sent as a negative int (0x1B)", PROTO),
    m("proto-nint-sign", "p2cfg/protocol/commands.py",
      "value if kind == ArgType.INT else -value", "value", "negative argument decoded positive", PROTO),
    m("proto-str-nul", "p2cfg/protocol/commands.py", '(b"\\x00" if nul else b"")',
      '(b"\\x00" if not nul else b"")', "NUL of a string argument inverted", PROTO),
    m("proto-sip-endian", "p2cfg/protocol/packets.py",
      'value = int.from_bytes(data[pos : pos + width], "little"',
      'value = int.from_bytes(data[pos : pos + width], "big"', "packet fields read big-endian", PROTO),
    m("proto-max-tries", "p2cfg/protocol/handshake.py", "if self.attempts.tries >= MAX_TRIES:",
      "if self.attempts.tries > MAX_TRIES:", "one try more than the limit", PROTO),
    m("proto-two-bytes-sign", "p2cfg/protocol/commands.py",
      "value - 0x10000 if value >= 0x8000 else value", "value - 0x10000 if value > 0x8000 else value",
      "0x8000 not negative", PROTO),
    # ---------------------------------------------------------------- link
    m("link-port-zero", "p2cfg/link.py", "not 1 <= port <= 65535", "not 0 <= port <= 65535",
      "TCP port 0 accepted", LINK),
    m("link-config-window", "p2cfg/link.py", "asked[0][1] + window < read_by", "asked[0][1] < read_by",
      "a CONFIG request expires before its reply could come", LINK),
    m("link-rfc2217-timeout", "p2cfg/link.py",
      '    if "timeout" in parse_qs(urlsplit(url).query):\n        return url',
      '    if False:\n        return url', "the URL's own timeout= overridden", LINK),
    m("link-loopback-echoes", "p2cfg/link.py", "if a.echoes >= 3 or", "if a.echoes > 3 or",
      "three echoes not called a loopback", LINK),
    # ---------------------------------------------------------------- sim
    m("sim-watchdog-units", "p2cfg/sim/robot.py", "return self._last_valid + ms / 1000.0",
      "return self._last_valid + ms / 100.0", "watchdog ms read as centiseconds", SIM),
    m("sim-rotvel-x10", "p2cfg/sim/robot.py", '"rot_vel": round(drive.w * 10)',
      '"rot_vel": round(drive.w)', "ROTVEL not in 0.1 deg/s", SIM),
    m("sim-arc-sign", "p2cfg/sim/kinematics.py", "self.y -= radius * (math.cos(th1) - math.cos(th0))",
      "self.y += radius * (math.cos(th1) - math.cos(th0))", "arc bends the wrong way", SIM_CAL),
    m("sim-step-midpoint", "p2cfg/sim/kinematics.py", "mid = math.radians(self.th + dth / 2)",
      "mid = math.radians(self.th)", "odometry integrates at the start heading", SIM_CAL),
    m("sim-vel2-swap", "p2cfg/sim/kinematics.py", "self.rot_cmd = math.degrees((right - left) / self.track)",
      "self.rot_cmd = math.degrees((left - right) / self.track)", "VEL2 left/right swapped", SIM),
    m("sim-wheel-vel-swap", "p2cfg/sim/kinematics.py", "return round(self.v - half), round(self.v + half)",
      "return round(self.v + half), round(self.v - half)", "SIP wheel velocities swapped", SIM),
    m("sim-truth-swap", "p2cfg/sim/kinematics.py",
      "dth = (d_right - d_left) / (self.track * self.physics.track_scale)",
      "dth = (d_left - d_right) / (self.track * self.physics.track_scale)",
      "true pose turns the other way", SIM_CAL),
    m("sim-head-long-way", "p2cfg/sim/kinematics.py", "delta = (degrees - self.th + 180.0) % 360.0 - 180.0",
      "delta = (degrees - self.th) % 360.0", "HEAD turns the long way round", SIM),
    m("sim-thpos-radians", "p2cfg/sim/kinematics.py", "th = round(self.th * THPOS_PER_TURN / 360.0)",
      "th = round(math.radians(self.th) * THPOS_PER_TURN / 360.0)", "THPOS from radians", SIM),
    m("sim-fault-count", "p2cfg/sim/faults.py", "if self.used < self.count:", "if self.used <= self.count:",
      "a counted fault fires once too often", SIM),
    # ---------------------------------------------------------------- fileio
    m("fileio-no-fsync", "p2cfg/fileio.py", "            os.fsync(fd)\n        finally:",
      "            pass\n        finally:", "the temporary is not fsynced", FILEIO),
    m("fileio-tmp-elsewhere", "p2cfg/fileio.py", "suffix=\".tmp\",\n                                   dir=directory)",
      "suffix=\".tmp\",\n                                   dir=None)",
      "temporary written in the system temp directory", FILEIO),
    m("fileio-no-dir-fsync", "p2cfg/fileio.py", "        _fsync_dir(directory)\n    except OSError",
      "        pass\n    except OSError", "the directory is not fsynced after the rename", FILEIO),
    m("fileio-new-mode", "p2cfg/fileio.py", "bits = 0o666 & ~umask", "bits = 0o644",
      "new files ignore the umask", FILEIO),
    m("fileio-replace-lost", "p2cfg/fileio.py", "        os.replace(tmp, target)\n        tmp = None",
      "        tmp = tmp\n        tmp = None", "the rename is lost", FILEIO),
    # ---------------------------------------------------------------- writeguard
    m("guard-name-kind", "p2cfg/writeguard.py", "    return said == kind", "    return True",
      "a name that says one kind (.rop, .flash.yaml) accepts any", GUARD),
    m("guard-ident-case", "p2cfg/writeguard.py", "mine[key].lower() != theirs[key].lower()",
      "mine[key] != theirs[key]", "identity compared case-sensitively", GUARD),
    m("guard-unreadable-force", "p2cfg/writeguard.py",
      'if there == "empty" or (there == "unreadable" and force):',
      'if there == "empty" or there == "unreadable":', "an unreadable file replaced without --force",
      GUARD),
    # ---------------------------------------------------------------- yamlio
    m("yaml-leading-zero", "p2cfg/yamlio.py",
      "            if _LEADING_ZERO.match(text):\n                return _AMBIGUOUS",
      "            if False:\n                return _AMBIGUOUS", "017 read as 17 without a word", YAML),
    m("yaml-column", "p2cfg/yamlio.py", "                return mark.line + 1, mark.column + 1",
      "                return mark.line + 1, mark.column", "columns counted from 0", YAML),
    m("yaml-ancestor", "p2cfg/yamlio.py", "            path = path[:-1]\n            key = False",
      "            return 1, 1", "a missing key placed at 1:1, not at its section", YAML),
    # ---------------------------------------------------------------- editing
    m("edit-list-index", "p2cfg/addressing.py", "isinstance(elem, int) and 0 <= elem < len(node)",
      "isinstance(elem, int) and 0 <= elem <= len(node)",
      "one past the end of a list", EDIT),
    m("edit-neg-inf", "p2cfg/scalars.py", 'return ".inf" if value > 0 else "-.inf"', 'return ".inf"',
      "-inf written as .inf", EDIT),
    # ---------------------------------------------------------------- params
    m("aria-int-max", "p2cfg/params/aria.py", "if value > INT_MAX or value < INT_MIN:",
      "if value >= INT_MAX or value < INT_MIN:", "INT_MAX itself refused", ARIA),
    m("aria-format-4", "p2cfg/params/aria.py", 'text = f"{value:.5f}"', 'text = f"{value:.4f}"',
      "doubles written with 4 decimals", ARIA),
    m("aria-hex-sign", "p2cfg/params/aria.py", "value = int(hexm.group(1) + hexm.group(2), 16)",
      "value = int(hexm.group(2), 16)", "strtol's 0x-10 read as +16", ARIA),
    m("plot-first-file", "p2cfg/params/plot.py",
      "    for doc in reversed(docs):\n        line = _line(doc, (section, key))",
      "    for doc in docs:\n        line = _line(doc, (section, key))",
      "the first file, not the last, named as the one that sets a key", PLOT),
    m("plot-exclusive", "p2cfg/params/plot.py", "(value < minimum or (exclusive and value <= minimum))",
      "(value < minimum)", "exclusive minimum accepted", PLOT),
    # ---------------------------------------------------------------- flash
    m("rop-pad-boundary", "p2cfg/flash/rop.py", "head = head.ljust(PAD) if len(head) < PAD else head + \" \"",
      "head = head.ljust(PAD) if len(head) <= PAD else head + \" \"",
      "a head exactly PAD long gets no space before ';'", FLASH),
    m("rop-kept-entry", "p2cfg/flash/rop.py",
      "        elif prev is not None:\n            out.append(RopEntry(prev.key, prev.value, prev.comment))",
      "        elif False:\n            out.append(RopEntry(prev.key, prev.value, prev.comment))",
      "base entries not set are dropped", FLASH),
    m("rop-column", "p2cfg/flash/rop.py", "col = len(key) + (len(m.group(2)) if value else 1) + 1",
      "col = len(key) + (len(m.group(2)) if value else 1)", "value column off by one", FLASH),
    m("rop-continuation", "p2cfg/flash/rop.py", "else line[PAD + 1:].lstrip()", "else line[PAD:].lstrip()",
      "a continuation without a space keeps its ';'", FLASH),
    m("convert-min", "p2cfg/flash/convert.py", "(spec.minimum is None or value >= spec.minimum)",
      "(spec.minimum is None or value > spec.minimum)", "the minimum itself not a CONFIG value", FLASH),
    m("convert-kept-values", "p2cfg/flash/convert.py", '    if extra:\n        section["values"] = extra',
      '    if False:\n        section["values"] = extra', "the .rop-only values dropped from an image",
      FLASH),
    m("convert-kept-comments", "p2cfg/flash/convert.py",
      '    if comments:\n        section["comments"] = comments',
      '    if False:\n        section["comments"] = comments', "the .rop's own comments dropped", FLASH),
    m("push-aria-le1", "p2cfg/flash/push.py", "if abs(value) <= 1:", "if abs(value) < 1:",
      "ARIA's |value| <= 1 rule as < 1", PUSH),
    m("push-pid-zero", "p2cfg/flash/push.py", "            if value > 0:\n                if value != int(value):",
      "            if value >= 0:\n                if value != int(value):", "a PID of 0 is sent", PUSH),
    m("rename-max", "p2cfg/flash/rename.py", "if len(name) > MAX_NAME:", "if len(name) >= MAX_NAME:",
      "a 19-character name refused", RENAME),
    m("rename-strip", "p2cfg/flash/rename.py", "if name != name.strip():", "if name != name.rstrip():",
      "leading spaces allowed in a robot name", RENAME),
    # ---------------------------------------------------------------- fleet
    m("fleet-jobs", "p2cfg/fleet/run.py", "max_workers=max(1, min(jobs, len(items)))",
      "max_workers=max(1, min(jobs, len(items)) - 1)", "one worker fewer: robots wait for others",
      FLEET),
    m("fleet-timeout-typed", "p2cfg/fleet/ops.py", 'if "timeout" in self.typed or robot.timeout is None:',
      "if robot.timeout is None:", "a typed --timeout loses to the fleet file's", FLEET),
    m("fleet-exit-unreachable", "p2cfg/fleet/ops.py",
      "            return EXIT_UNREACHABLE\n        return EXIT_OK if self.ok",
      "            return EXIT_FAILED\n        return EXIT_OK if self.ok", "wrong exit code", FLEET),
    m("fleet-subclass-case", "p2cfg/fleet/ops.py", "ident.subclass.lower() != robot.subclass.lower()",
      "ident.subclass != robot.subclass", "subclass compared case-sensitively", FLEET),
    m("fleet-sim-not", "p2cfg/fleet/ops.py", "if sim and not robot.simulator:", "if sim and robot.simulator:",
      "a dropped not", FLEET),
    # ---------------------------------------------------------------- calibrate
    m("cal-proportional", "p2cfg/calibrate.py", "return round(old * reported / measured)",
      "return round(old * measured / reported)", "the ratio upside down", CAL),
    m("cal-drift-sign", "p2cfg/calibrate.py", "excess = -2.0 * track * lateral / (distance * distance)",
      "excess = 2.0 * track * lateral / (distance * distance)", "drift corrected the wrong way", CAL),
    m("cal-measured-zero", "p2cfg/calibrate.py", "if measured <= 0 or not (1 / MAX_RATIO",
      "if measured < 0 or not (1 / MAX_RATIO", "a measured 0 divides by zero", CAL),
    # ---------------------------------------------------------------- validation
    m("valid-excl-min", "p2cfg/validation/fast.py", "if xlo is not None and v <= xlo:",
      "if xlo is not None and v < xlo:", "exclusiveMinimum as minimum", VALID),
    m("valid-min", "p2cfg/validation/fast.py", "if lo is not None and v < lo:",
      "if lo is not None and v <= lo:", "minimum as exclusive", VALID),
    m("valid-missing-pos", "p2cfg/validation/messages.py",
      "line, col = doc.position(path, key=True) if path else (1, 1)", "line, col = (1, 1)",
      "a key missing inside a section reported at 1:1", VALID),
    m("valid-line-col", "p2cfg/validation/report.py", 'f"{safe(path)}:{p.line}:{p.column}: "',
      'f"{safe(path)}:{p.column}:{p.line}: "', "line and column swapped", CLI),
    # ---------------------------------------------------------------- cli
    m("cli-validate-exit", "p2cfg/cli/validate.py", "    if not result.ok:\n        sys.exit(1)",
      "    if not result.ok:\n        sys.exit(0)", "invalid files exit 0", CLI),
    m("cli-interrupt-exit", "p2cfg/cli/_context.py",
      '"interrupted (Ctrl-C)", 130)\n            sys.exit(130)',
      '"interrupted (Ctrl-C)", 130)\n            sys.exit(1)', "Ctrl-C exits 1", CLI),
    m("cli-usage-exit", "p2cfg/cli/_context.py", "        exc.exit_code = EXIT_USAGE",
      "        exc.exit_code = 1", "usage errors exit 1", CLI),
    # ---------------------------------------------------------------- api
    m("api-would-send", "p2cfg/api.py", "ok = (STATUS_CHANGED, STATUS_UNCHANGED, STATUS_WOULD_SEND)",
      "ok = (STATUS_CHANGED, STATUS_UNCHANGED)", "a dry run's fields counted as refused", API),
    # ---------------------------------------------------------------- commandtable
    m("cmd-working-zero", "p2cfg/commandtable.py", "return self.working[:1] if arg >= 0 else self.working[1:]",
      "return self.working[:1] if arg > 0 else self.working[1:]", "SETA 0 names the decel", CMD),
    m("cmd-two-bytes-order", "p2cfg/commandtable.py", "return hi, lo, encode_two_bytes(hi, lo)",
      "return hi, lo, encode_two_bytes(lo, hi)", "HI,LO swapped", CMD),
    m("cmd-range-high", "p2cfg/commandtable.py", "if not low <= value <= high:",
      "if not low <= value < high:", "the top of a range refused", CMD),
    # ---------------------------------------------------------------- small modules
    m("argcheck-flag", "p2cfg/argcheck.py",
      "    if not isinstance(value, bool):\n        raise SettingError(f\"{name} must be True or False",
      "    if False:\n        raise SettingError(f\"{name} must be True or False",
      "a skipped argument check: 'no' is a yes", ARGS),
    m("argcheck-positive", "p2cfg/argcheck.py", "or not isinstance(value, int) or value <= 0:",
      "or not isinstance(value, int) or value < 0:", "jobs=0 accepted", ARGS),
    m("text-c1", "p2cfg/text.py", "elif code < 0x20 or code == 0x7F or 0x80 <= code < 0xA0:",
      "elif code < 0x20 or code == 0x7F:", "C1 controls printed raw", TEXT),
    m("memo-maxsize", "p2cfg/memo.py", "if len(values) >= maxsize:", "if len(values) > maxsize:",
      "the cache holds one entry more", MEMO),
]

"""Property tests: hostile input gives only the project's own results, events or errors.

Invariant everywhere: a result, a decoder/connection event, or a
``p2cfg.errors.P2cfgError`` -- never another exception -- within a generous per-example
time.  Examples are bounded (150 per property); ``HYPOTHESIS_PROFILE=long`` runs 20,000
(docs/fuzzing.md).
"""

from __future__ import annotations

from typing import Any

from hypothesis import given
from hypothesis import strategies as st

from p2cfg.errors import P2cfgError, RemoteProtocolError
from p2cfg.protocol import (
    CONFIG_FIELD_NAMES,
    NEED_DATA,
    CommandArgs,
    ConfigPacket,
    Connection,
    CorruptFrame,
    Frame,
    FrameDecoder,
    Garbage,
    Identity,
    Role,
    SendCommand,
    Sip,
    decode_command,
    encode_frame,
    parse_config,
    parse_identity,
    parse_sip,
)
from p2cfg.protocol.connection import (
    CommandReceived,
    ConfigReply,
    IdentityReply,
    MalformedPacket,
    OtherPacket,
    SipReceived,
    State,
    SyncEcho,
)
from tests.reliability.fuzz import bounded, fuzz_settings

EVENT_TYPES = (SyncEcho, IdentityReply, ConfigReply, SipReceived, OtherPacket, MalformedPacket,
               CommandReceived, CorruptFrame, Garbage)

# ------------------------------------------------------------------ strategies

frame_bodies = st.binary(min_size=1, max_size=195)
wire_bytes = st.one_of(
    st.binary(max_size=600),
    # frames and junk interleaved, with FA/FB over-represented
    st.lists(st.one_of(frame_bodies.map(encode_frame), st.binary(max_size=20),
                       st.sampled_from([b"\xfa", b"\xfb", b"\xfa\xfb", b"\xfa\xfb\xff", b"\xfa\xfb\x03"])),
             max_size=12).map(b"".join),
)


@st.composite
def chunked(draw: Any, data_strategy: Any = wire_bytes) -> tuple[bytes, list[bytes]]:
    data = draw(data_strategy)
    cuts = sorted(draw(st.lists(st.integers(0, len(data)), max_size=10)))
    pieces, last = [], 0
    for c in cuts + [len(data)]:
        pieces.append(data[last:c])
        last = c
    return data, pieces


def drain_decoder(d: FrameDecoder) -> list[object]:
    out = []
    for _ in range(10_000):
        ev = d.next()
        if ev is NEED_DATA:
            return out
        out.append(ev)
    raise AssertionError("the decoder did not return NEED_DATA after 10,000 events")


# ------------------------------------------------------------------ the frame decoder


@fuzz_settings(200)
@given(chunked())
def test_decoder_any_chunking_same_frames(sample: tuple[bytes, list[bytes]]) -> None:
    data, pieces = sample
    with bounded("decoder"):
        whole = FrameDecoder()
        whole.feed(data)
        ref = drain_decoder(whole)
        split = FrameDecoder()
        got: list[object] = []
        for piece in pieces:
            split.feed(piece)
            got += drain_decoder(split)
    for ev in ref + got:
        assert isinstance(ev, (Frame, CorruptFrame, Garbage))
    assert [e for e in got if isinstance(e, Frame)] == [e for e in ref if isinstance(e, Frame)]
    assert whole.pending == split.pending <= 199
    # nothing is lost or invented: garbage + frames + what is pending account for every byte
    consumed = sum(len(e.data) if isinstance(e, Garbage) else len(e.wire) if isinstance(e, Frame) else 1
                   for e in ref)
    assert consumed + whole.pending == len(data)


@fuzz_settings(150)
@given(st.lists(frame_bodies, min_size=1, max_size=6),
       st.lists(st.binary(max_size=30).map(lambda b: b.replace(b"\xfa", b"")), min_size=7, max_size=7))
def test_decoder_finds_every_frame_between_garbage(bodies: list[bytes], junk: list[bytes]) -> None:
    stream = junk[0] + b"".join(encode_frame(b) + j for b, j in zip(bodies, junk[1:], strict=False))
    d = FrameDecoder()
    d.feed(stream)
    frames = [e.body for e in drain_decoder(d) if isinstance(e, Frame)]
    assert frames == bodies


# ------------------------------------------------------------------ packet parsers


@fuzz_settings(200)
@given(st.binary(max_size=400))
def test_parse_config_never_raises(data: bytes) -> None:
    with bounded("parse_config"):
        cfg = parse_config(data)
    assert isinstance(cfg, ConfigPacket)
    assert set(cfg.values) | set(cfg.absent) == set(CONFIG_FIELD_NAMES)
    assert not set(cfg.values) & set(cfg.absent)
    for value in cfg.values.values():
        assert isinstance(value, (int, str))


@fuzz_settings(200)
@given(st.binary(max_size=300))
def test_parse_identity_result_or_remote_error(data: bytes) -> None:
    with bounded("parse_identity"):
        try:
            ident = parse_identity(data)
        except RemoteProtocolError:
            assert data.count(b"\x00") < 3
            return
    assert isinstance(ident, Identity)
    for text in (ident.name, ident.robot_class, ident.subclass):
        assert isinstance(text, str) and "\x00" not in text
        assert all(ord(ch) < 128 for ch in text), "non-ASCII robot bytes must come back escaped"


@fuzz_settings(200)
@given(st.sampled_from([0x32, 0x33, 0x30, 0x3F]), st.binary(max_size=300))
def test_parse_sip_never_raises(packet_type: int, data: bytes) -> None:
    with bounded("parse_sip"):
        sip = parse_sip(packet_type, data)
    assert isinstance(sip, Sip)
    assert len(sip.sonar) <= 255
    assert all(isinstance(v, int) for v in sip.fields.values())


@fuzz_settings(200)
@given(frame_bodies)
def test_decode_command_never_raises(body: bytes) -> None:
    with bounded("decode_command"):
        cmd = decode_command(body)
    assert isinstance(cmd, CommandArgs)
    assert cmd.command == body[0]
    assert cmd.arg is None or isinstance(cmd.arg, (int, bytes))


# ------------------------------------------------------------------ the connection, both roles


def _feed(conn: Connection, pieces: list[bytes]) -> list[object]:
    events: list[object] = []
    for piece in pieces:
        conn.receive_data(piece)
        for _ in range(10_000):
            ev = conn.next_event()
            if ev is NEED_DATA:
                break
            assert isinstance(ev, EVENT_TYPES), type(ev)
            events.append(ev)
        else:  # pragma: no cover
            raise AssertionError("the connection did not return NEED_DATA")
    return events


@fuzz_settings(200)
@given(st.sampled_from(list(Role)), st.sampled_from(list(State)), chunked())
def test_connection_arbitrary_bytes_only_events(role: Role, state: State, sample: tuple[bytes, list[bytes]]) -> None:
    conn = Connection(role)
    conn.state = state
    with bounded("connection"):
        try:
            events = _feed(conn, sample[1])
        except P2cfgError:
            return
    assert conn.state in State
    if role is Role.HOST:
        assert not any(isinstance(e, CommandReceived) for e in events)
    else:
        assert all(isinstance(e, (CommandReceived, CorruptFrame, Garbage)) for e in events)


@fuzz_settings(150)
@given(st.sampled_from(list(State)),
       st.lists(st.tuples(st.integers(-5, 300),
                          st.one_of(st.none(), st.integers(-40000, 40000), st.binary(max_size=260)),
                          st.booleans()), max_size=8),
       chunked())
def test_host_sends_and_receives_interleaved(state: State, sends: list[tuple[int, Any, bool]],
                                             sample: tuple[bytes, list[bytes]]) -> None:
    """Sending any command (legal or not) and receiving any bytes: bytes, events or P2cfgError."""
    conn = Connection(Role.HOST)
    conn.state = state
    pieces = sample[1]
    for i, (command, arg, nul) in enumerate(sends):
        try:
            out = conn.send(SendCommand(command, arg, nul))
            assert isinstance(out, bytes) and len(out) <= 200
        except P2cfgError:
            pass
        if i < len(pieces):
            _feed(conn, [pieces[i]])


# ------------------------------------------------------------------ the client handshake policy


@fuzz_settings(150)
@given(st.lists(st.tuples(st.floats(0.0, 0.6), st.sampled_from(["echo0", "echo1", "ident", "config", "sip",
                                                                 "corrupt", "garbage", "other", "malformed",
                                                                 "timeout"])),
                max_size=60),
       st.booleans())
def test_handshake_policy_any_event_order_ends_by_deadline(steps: list[tuple[float, str]], auto: bool) -> None:
    from p2cfg.protocol.handshake import ClientHandshake

    conn = Connection(Role.HOST)
    hs = ClientHandshake(conn, now=0.0, deadline=3.0, bauds=(9600, 38400, 19200) if auto else (9600,),
                         auto_baud=auto)
    hs.start(0.0)
    now = 0.0
    make = {
        "echo0": lambda: SyncEcho(0), "echo1": lambda: SyncEcho(1),
        "ident": lambda: IdentityReply(Identity("R", "Pioneer", "p3dx-sh")),
        "config": lambda: ConfigReply(ConfigPacket({"Type": "Pioneer"})),
        "sip": lambda: SipReceived(Sip(False, {})), "corrupt": lambda: CorruptFrame("bad checksum", b"\xfa\xfb"),
        "garbage": lambda: Garbage(b"xx"), "other": lambda: OtherPacket(0x77, b""),
        "malformed": lambda: MalformedPacket(2, b"", "0 of 3 strings"),
    }
    for dt, kind in steps:
        now += dt
        if hs.finished:
            break
        if kind == "timeout" or now >= hs.wait_until:
            hs.on_timeout(max(now, hs.wait_until))
        else:
            hs.on_event(make[kind](), now)
    # then silence: it must end by its deadline, within a bounded number of timeouts
    for _ in range(1000):
        if hs.finished:
            break
        now = max(now, hs.wait_until)
        hs.on_timeout(now)
        assert hs.finished or hs.wait_until <= 3.0 + 1e-9, "a wait beyond the deadline"
    assert hs.finished, "the handshake did not end in silence"


# ------------------------------------------------------------------ the .p importer


def _p_lines() -> Any:
    from p2cfg.params.model import load_catalog

    cat = load_catalog()
    sections = [s.name for s in cat.sections.values()]
    keys = [k for _, k in cat.all_keys()]
    token = st.one_of(
        st.sampled_from(["0", "1", "-1", "true", "false", "250.0", "1e309", "nan", "0x10", "99999999999",
                         "", ";", "#", "\t", "yes", "1,2,3", "-0.0", "inf", "0x", "+", "."]),
        st.text(alphabet=st.characters(min_codepoint=0x20, max_codepoint=0x7E), max_size=12),
    )
    line = st.one_of(
        st.sampled_from(sections).map(lambda s: f"Section {s}"),
        st.tuples(st.sampled_from(keys), st.lists(token, max_size=6)).map(lambda t: " ".join([t[0], *t[1]])),
        st.text(max_size=40),
        st.sampled_from([";SectionFlags for General settings: ", "ConfigVersion 2.0", "Section", "Section "]),
    )
    return st.lists(line, max_size=30).map("\n".join)


@fuzz_settings(150)
@given(st.one_of(_p_lines().map(lambda t: t.encode("utf-8", "surrogatepass")), st.binary(max_size=400)),
       st.sampled_from([None, "robot-type", "robot-name"]))
def test_p_importer_result_or_param_file_error(data: bytes, kind: str | None) -> None:
    from p2cfg.params.aria import ImportResult, read_p

    with bounded(".p import"):
        try:
            result = read_p(data, path="fuzz.p", kind=kind, name="Fuzz")
        except P2cfgError:
            return
    assert isinstance(result, ImportResult)
    assert isinstance(result.data, dict)


@fuzz_settings(100)
@given(_p_lines())
def test_p_import_then_export_does_not_crash(text: str) -> None:
    """What the importer accepts, the exporter renders or refuses with our own error."""
    from p2cfg.params.aria import read_p, write_p

    try:
        result = read_p(text.encode("utf-8", "surrogatepass"), path="fuzz.p", name="Fuzz")
    except P2cfgError:
        return
    with bounded(".p export"):
        try:
            out = write_p(result.data)
        except P2cfgError:
            return
    assert isinstance(out, str)


# ------------------------------------------------------------------ the YAML loader and the schema check

yaml_scalars = st.sampled_from(["yes", "no", "on", "off", "y", "~", "null", "017", "0o17", "0x1F", "1_000",
                                "1:30", ".inf", ".nan", "1e3", "-0", "true", "'q'", '"\\e[2J"', "&a x", "*a",
                                "!!python/object:os.system", "!!binary aGk=", "[", "]", "{", "}", "|", ">",
                                "- ", "? ", "%YAML 1.1", "---", "...", "\t", "#c", "2001-12-14"])
yaml_text = st.lists(
    st.tuples(st.integers(0, 3), st.one_of(st.sampled_from(["kind", "name", "General settings", "RobotRadius",
                                                            "Sonar parameters", "SonarUnit", "MaxVelocity"]),
                                           st.text(max_size=8)),
              st.one_of(yaml_scalars, st.text(max_size=10), st.just(""))),
    max_size=25,
).map(lambda rows: "\n".join("  " * depth + f"{k}: {v}" for depth, k, v in rows))


@fuzz_settings(200)
@given(st.one_of(yaml_text, yaml_text.map(lambda t: "kind: robot-name\nname: F\n" + t),
                 yaml_text.map(lambda t: "kind: robot-type\n" + t)))
def test_yaml_loader_and_schema_check_never_raise(text: str) -> None:
    from p2cfg.kinds import check_doc
    from p2cfg.yamlio import Problem, YamlDoc, load_yaml

    with bounded("load_yaml + check_doc"):
        doc = load_yaml(text, "fuzz.yaml")
        assert isinstance(doc, YamlDoc)
        problems = check_doc(doc)
    for p in problems:
        assert isinstance(p, Problem) and p.line >= 1 and p.column >= 1


@fuzz_settings(150)
@given(st.binary(max_size=500))
def test_yaml_loader_bytes_never_raise(data: bytes) -> None:
    from p2cfg.kinds import check_doc
    from p2cfg.yamlio import load_yaml

    with bounded("load_yaml(bytes)"):
        doc = load_yaml(data, "fuzz.yaml")
        check_doc(doc)


@fuzz_settings(150)
@given(st.one_of(yaml_text, st.text(max_size=300)))
def test_param_file_reader_result_or_param_file_error(text: str) -> None:
    from p2cfg.params.io import parse_param_text

    with bounded("parse_param_text"):
        try:
            data = parse_param_text(text, "fuzz.yaml")
        except P2cfgError:
            return
    assert isinstance(data, dict)


@fuzz_settings(100)
@given(yaml_text.map(lambda t: "kind: robot-name\nname: F\nGeneral settings:\n  RobotRadius: 250.0\n" + t),
       st.sampled_from(["RobotRadius=260", "General settings.RobotRadius=1e3", "SonarUnit[3].x=5",
                        "Nope=1", "RobotRadius=yes", "RobotRadius=", "=1", "RobotRadius=\x1b[2J"]))
def test_editing_result_or_p2cfg_error(text: str, assignment: str) -> None:
    """The in-place editor behind `params set` (dry run): a plan or our own error."""
    import tempfile
    from pathlib import Path

    from p2cfg.editing import set_values

    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "F.yaml"
        path.write_text(text, encoding="utf-8", errors="surrogatepass")
        before = path.read_bytes()
        with bounded("edit"):
            try:
                set_values(path, [assignment], dry_run=True)
            except P2cfgError:
                pass
        assert path.read_bytes() == before, "a dry run changed the file"

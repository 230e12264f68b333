"""``p2cfg demo``: the main job, step by step, against a simulated robot."""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import click

from p2cfg.cli._context import get_app, handle_errors
from p2cfg.errors import P2cfgError

STEPS_TOTAL = 10


def _run(step: int, title: str, args: list[str], *, env: dict[str, str], ok: tuple[int, ...] = (0,),
         grep: str | tuple[str, ...] | None = None) -> int:
    if title:
        click.secho(f"\n[{step}/{STEPS_TOTAL}] {title}", bold=True)
    shown = " ".join(shlex.quote(a) for a in ["p2cfg", *args])
    words = (grep,) if isinstance(grep, str) else grep
    click.echo(f"$ {shown}" + (f"   # lines with {' / '.join(words)}" if words else ""))
    proc = subprocess.run([sys.executable, "-m", "p2cfg", *args], env=env, text=True,
                          capture_output=True, timeout=120)
    for line in (proc.stdout + proc.stderr).rstrip("\n").splitlines():
        if words is None or any(w in line for w in words):
            click.echo(f"  {line.strip() if grep else line}")
    if proc.returncode not in ok:
        raise P2cfgError(f"demo step {step} ({title}) exited with {proc.returncode}")
    return proc.returncode


def _start_sim(name: str, use_pty: bool) -> tuple[subprocess.Popen[str] | None, str]:
    if not use_pty:
        return None, f"sim://p3dx-sh?name={name}"
    proc = subprocess.Popen(
        [sys.executable, "-m", "p2cfg", "sim", "--pty", "--model", "p3dx-sh", "--name", name],
        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
    )
    assert proc.stdout is not None
    line = proc.stdout.readline().strip()
    if not line:
        proc.kill()
        proc.wait()
        return None, f"sim://p3dx-sh?name={name}"
    return proc, line


@click.command()
@click.option("--keep", is_flag=True, help="Keep the scratch directory and print where it is.")
@click.option("--no-pty", is_flag=True, help="Use the in-process sim:// port instead of a pseudo-terminal.")
@handle_errors
def demo(keep: bool, no_pty: bool) -> None:
    """Walk through the main job against an embedded simulated robot.

    Starts a simulated Pioneer 3-DX behind a real pseudo-terminal (the same
    serial code path as a USB adapter; the in-process sim:// port where the
    platform has no ptys), then runs the commands a user would, printing each
    one so you can repeat it on your own robot: identify the robot, find its
    parameter files, show and validate a setting, change it in a scratch copy,
    write it back and read it back, then read the robot's FLASH values and
    write them as the vendor tool's .rop file, with the vendor step.

    \b
    Examples:
      p2cfg demo
      p2cfg demo --keep      # keep the scratch parameter files to look at
    """
    app = get_app()
    sim, port = _start_sim("DemoBot", not no_pty and os.name == "posix")
    scratch = Path(tempfile.mkdtemp(prefix="p2cfg-demo-"))
    env = dict(os.environ)
    env["P2CFG_PORT"] = port
    env.pop("P2CFG_PARAMS", None)
    started = time.monotonic()
    try:
        how = "a pseudo-terminal" if sim else "the in-process sim:// port"
        click.echo(f"A simulated p3dx-sh robot named DemoBot is listening on {how}: {port}")
        click.echo("(set P2CFG_PORT or --port to your robot's port to do the same for real)")
        _run(1, "Who is the robot? (SYNC0/1/2 handshake, then CONFIG)", ["identify"], env=env)
        _run(2, "Which parameter files apply to it? (as ARIA looks them up)", ["lookup"], env=env)
        from p2cfg.resources import default_params_dir

        shipped = default_params_dir() / "p3dx-sh.yaml"
        scratch_params = scratch / "params"
        scratch_params.mkdir()
        shutil.copy2(shipped, scratch_params / "p3dx-sh.yaml")
        type_file = str(scratch_params / "p3dx-sh.yaml")
        name_file = str(scratch_params / "DemoBot.yaml")
        image = str(scratch / "DemoBot.flash.yaml")
        _run(3, "Show settings from the robot type's file (a scratch copy of it)",
             ["params", "get", type_file, "RobotRadius", "SonarNum"], env=env)
        _run(4, "Validate it against its schema", ["validate", type_file], env=env)
        _run(5, "Change a setting for this robot only: its name (override) file, created as needed",
             ["params", "set", name_file, "RobotRadius=260"], env=env)
        _run(6, "Read it back: the lookup now finds the name file on top of the type file",
             ["lookup", "--params-dir", str(scratch_params)], env=env)
        _run(6, "", ["params", "show", "--effective", type_file, name_file, "-o", "json"],
             env=env, grep="RobotRadius")
        _run(7, "Save the robot's FLASH values (its CONFIG packet) to an image file",
             ["robot", "pull", image], env=env)
        _run(8, "Change a working value in the image and push it to the robot, verified",
             ["params", "set", image, "TransVelMax=900"], env=env)
        _run(8, "", ["robot", "push", image], env=env)
        _run(9, "Validate the image, as CI would", ["validate", image, name_file], env=env)
        rop = str(scratch / "DemoBot.rop")
        _run(10, "Write the vendor tool's .rop file, to make the values permanent with ARCOScf",
             ["robot", "pull", rop], env=env,
             grep=("wrote", "simulator", "real robot", "ARCOScf", "verify", "This file"))
        _run(10, "", ["validate", rop], env=env)
    finally:
        if sim is not None:
            sim.terminate()
            try:
                sim.wait(5)
            except subprocess.TimeoutExpired:
                sim.kill()
                sim.wait()
        if keep:
            click.echo(f"\nscratch files kept in {scratch}")
        else:
            shutil.rmtree(scratch, ignore_errors=True)
    app.info(f"\nDemo finished in {time.monotonic() - started:.1f} s.  Next: p2cfg --help, "
             "or p2cfg --port /dev/ttyUSB0 identify on a real robot.")

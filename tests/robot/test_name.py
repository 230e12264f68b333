"""``p2cfg name``: print the robot's name; rename it in a FLASH image and its override file."""

from __future__ import annotations

import json

from p2cfg.flash import read_image

from .conftest import sha


def pull(run, tmp_path, name="Rover"):
    target = tmp_path / f"{name}.flash.yaml"
    assert run("robot", "pull", str(target), port=f"sim://p3dx-sh?name={name}&pace=0").exit_code == 0
    return target


def test_name_prints_the_robots_name(run):
    assert run("name", port="sim://p3dx-sh?name=Rover&pace=0").output == "Rover\n"
    data = json.loads(run("name", "-o", "json", port="sim://p3dx-sh?name=Rover&pace=0").output)
    assert data["name"] == "Rover" and data["config_name"] == "Rover" and data["subclass"] == "p3dx-sh"


def test_rename_creates_the_override_and_a_sim_booted_from_the_image_answers(run, tmp_path):
    image = pull(run, tmp_path)
    pdir = tmp_path / "params"
    pdir.mkdir()
    result = run("name", "Scout", "--image", str(image), "--params-dir", str(pdir))
    assert result.exit_code == 0, result.output
    assert result.output.splitlines()[:2] == [
        f"image {image}: Name 'Rover' -> 'Scout'",
        f"params: created {pdir / 'Scout.yaml'}",
    ]
    assert result.output.endswith("  Name  Scout\n")
    assert (pdir / "Scout.yaml").read_text() == (
        "# p2cfg robot parameters: Scout (robot name)\nkind: robot-name\nname: Scout\n")
    img = read_image(image)
    assert img.values["Name"] == "Scout" and img.identity["name"] == "Scout"
    # end to end: the simulator booted from the renamed image answers SYNC2 with the new name
    assert run("name", port=f"sim://p3dx-sh?flash={image}&pace=0").output == "Scout\n"
    ident = json.loads(run("identify", "-o", "json", port=f"sim://p3dx-sh?flash={image}&pace=0").output)
    assert ident["name"] == "Scout"


def test_rename_moves_an_existing_override_and_keeps_its_keys(run, tmp_path):
    image = pull(run, tmp_path)
    pdir = tmp_path / "params"
    pdir.mkdir()
    (pdir / "Rover.yaml").write_text("# p2cfg robot parameters: Rover (robot name)\nkind: robot-name\n"
                                     "name: Rover\nGeneral settings:\n  RobotRadius: 260.0          # mm\n")
    result = run("name", "Scout", "--image", str(image), "--params-dir", str(pdir))
    assert result.exit_code == 0, result.output
    assert f"params: renamed {pdir / 'Rover.yaml'} -> {pdir / 'Scout.yaml'}" in result.output
    assert not (pdir / "Rover.yaml").exists()
    assert (pdir / "Scout.yaml").read_text() == (
        "# p2cfg robot parameters: Scout (robot name)\nkind: robot-name\n"
        "name: Scout\nGeneral settings:\n  RobotRadius: 260.0          # mm\n")
    from p2cfg.yamlio import read_yaml

    assert read_yaml(pdir / "Scout.yaml").data["name"] == "Scout"


def test_rename_refuses_to_clobber_another_override(run, tmp_path):
    image = pull(run, tmp_path)
    pdir = tmp_path / "params"
    pdir.mkdir()
    (pdir / "Rover.yaml").write_text("kind: robot-name\nname: Rover\n")
    (pdir / "Scout.yaml").write_text("kind: robot-name\nname: Scout\n")
    before = sha(image)
    result = run("name", "Scout", "--image", str(image), "--params-dir", str(pdir))
    assert result.exit_code == 1 and "already exists" in result.output
    assert sha(image) == before and (pdir / "Rover.yaml").exists()


def test_invalid_names_are_refused(run, tmp_path):
    image = pull(run, tmp_path)
    before = sha(image)
    for bad, message in [("x" * 20, "at most 19"), ("caf\u00e9", "printable ASCII"),
                         ("a/b", "path separator"), ("", "empty"), ("tab\there", "printable ASCII")]:
        result = run("name", bad, "--image", str(image), "--params-dir", str(tmp_path))
        assert result.exit_code == 1, bad
        assert message in result.output, (bad, result.output)
    assert sha(image) == before
    assert run("name", "x" * 19, "--image", str(image), "--params-dir", str(tmp_path)).exit_code == 0


def test_new_name_needs_an_image(run):
    result = run("name", "Scout")
    assert result.exit_code == 2 and "--image" in result.output


def test_real_controller_gets_the_vendor_tool(run, tmp_path):
    image = pull(run, tmp_path)
    text = image.read_text().replace("  simulator: true\n", "  simulator: false\n")
    image.write_text(text)
    result = run("name", "Scout", "--image", str(image), "--params-dir", str(tmp_path))
    assert result.exit_code == 0
    assert "The robot itself is unchanged: p2cfg cannot write a controller's FLASH.\n" in result.output
    assert "To rename it, enter this value with ARCOScf (ARCOS firmware):\n  Name  Scout\n" in result.output


def test_attack_rename_refuses_a_new_name_file_that_names_another_robot(run, tmp_path):
    """re-attack: an existing Scout.yaml whose ``name:`` says another robot was kept without
    a word, so the renamed robot silently loaded another robot's values."""
    image = pull(run, tmp_path)
    pdir = tmp_path / "params"
    pdir.mkdir()
    other = "kind: robot-name\nname: Other  # kept\nGeneral settings:\n  RobotRadius: 260.0\n"
    (pdir / "Scout.yaml").write_text(other)
    before = image.read_bytes()
    result = run("name", "Scout", "--image", str(image), "--params-dir", str(pdir))
    assert result.exit_code == 2, result.output
    assert "is the name file of 'Other', not 'Scout'" in result.output
    assert "nothing changed" in result.output
    assert (pdir / "Scout.yaml").read_text() == other and image.read_bytes() == before
    forced = run("name", "Scout", "--image", str(image), "--params-dir", str(pdir), "--force")
    assert forced.exit_code == 0, forced.output
    assert f"params: updated {pdir / 'Scout.yaml'}" in forced.output
    assert (pdir / "Scout.yaml").read_text() == other.replace("Other", "Scout")


def test_attack_rename_into_a_missing_params_dir_says_how_to_make_it(run, tmp_path):
    image = pull(run, tmp_path)
    result = run("name", "Scout", "--image", str(image), "--params-dir", str(tmp_path / "nope"))
    assert result.exit_code != 0
    assert "the params directory does not exist" in result.output
    assert "mkdir" in result.output

"""The wrappers of the command-line tool: what they return, and the tool's
errors as ScrewdemError with its message and exit status."""

import copy
import os
import shutil
import signal
import struct
import threading
import time

import numpy as np
import pytest

import screwdem
from conftest import TINY_FEEDER, TINY_POUR


def test_a_bad_scene_is_exit_status_1_with_the_tool_s_message(tmp_path):
    scene = copy.deepcopy(TINY_POUR)
    scene["contact"] = {"sliding_frction": 0.3}
    with pytest.raises(screwdem.ScrewdemError) as e:
        screwdem.run(scene, out=tmp_path / "bad")
    assert e.value.exit_code == 1
    assert "unknown key 'contact.sliding_frction'" in e.value.message
    assert "exit status 1: error in the input" in str(e.value)
    assert e.value.command[1] == "run"


def test_a_bad_command_line_is_exit_status_2(tmp_path):
    with pytest.raises(screwdem.ScrewdemError) as e:
        screwdem.run(None, out=tmp_path / "usage", no_such_option=True)
    assert e.value.exit_code == 2
    assert "--no-such-option" in e.value.message
    assert screwdem.command("rnu", check=False).exit_code == 2


def test_a_failed_run_is_exit_status_3_and_its_folder_says_why(tmp_path):
    # no floor under the fill: particles leave the domain elsewhere than an outlet
    scene = copy.deepcopy(TINY_POUR)
    del scene["walls"]
    scene["domain"] = {"min": [0.0, 0.0, 0.0], "max": [0.02, 0.02, 0.04]}
    scene["settle"] = {"enabled": False}
    scene["run"] = {"duration": 0.2}
    with pytest.raises(screwdem.ScrewdemError) as e:
        screwdem.run(scene, out=tmp_path / "lost")
    assert e.value.exit_code == 3
    assert e.value.run.summary["status"] == "failed"
    assert "max_lost_fraction" in e.value.run.summary["message"]


def test_the_binary_is_found_from_the_argument_then_the_environment(tmp_path, monkeypatch, binary):
    with pytest.raises(screwdem.ScrewdemError, match="not an executable file"):
        screwdem.find_binary(tmp_path / "none")
    monkeypatch.setenv("SCREWDEM_BINARY", str(tmp_path / "none"))
    with pytest.raises(screwdem.ScrewdemError, match="SCREWDEM_BINARY names"):
        screwdem.find_binary()
    assert screwdem.find_binary(binary) == binary
    monkeypatch.delenv("SCREWDEM_BINARY")
    # PATH (or the build tree, when it is there) otherwise
    monkeypatch.setenv("PATH", str(binary.parent) + os.pathsep + os.environ["PATH"])
    assert screwdem.find_binary().name == "screwdem"


def stl_triangles(path):
    """The triangles of a binary STL file, as an (n, 3, 3) array."""
    data = path.read_bytes()
    (n,) = struct.unpack_from("<I", data, 80)
    records = np.frombuffer(data, dtype=np.dtype([("normal", "<f4", 3), ("vertices", "<f4", (3, 3)),
                                                  ("attribute", "<u2")]), count=n, offset=84)
    return records["vertices"].astype(float)


def test_generate_writes_the_mesh_it_reports(tmp_path):
    screw = screwdem.generate("A", out=tmp_path / "a.stl", facets_per_turn=64)
    triangles = stl_triangles(screw.path)
    assert len(triangles) == screw.triangles
    # the enclosed volume by the divergence theorem, against the figure printed
    volume = np.sum(np.einsum("ij,ij->i", triangles[:, 0], np.cross(triangles[:, 1], triangles[:, 2]))) / 6
    assert volume == pytest.approx(screw.volume, rel=1e-4)
    assert screw.blade_area_per_pitch == pytest.approx(1.021e-3, rel=1e-3)  # 1021.0 mm^2, README's table
    with pytest.raises(screwdem.ScrewdemError, match='no built-in screw design "Q"') as e:
        screwdem.generate("Q", out=tmp_path / "q.stl")
    assert e.value.exit_code == 1


def test_judge_gives_the_run_s_own_verdict(feeder_run, tmp_path):
    folder = tmp_path / "judged"
    shutil.copytree(feeder_run.folder, folder)
    (judgement,) = screwdem.judge(folder)
    assert judgement["regime"] == feeder_run.summary["regime"]
    assert judgement == screwdem.open_run(folder).judgement
    if shutil.which("gnuplot"):  # the plots' tool (setup.sh installs gnuplot-nox)
        assert (folder / "arch.png").is_file()


def test_range_bisects_on_probes_it_leaves_as_a_sweep_folder(tmp_path):
    base = tmp_path / "tiny-feeder.toml"
    base.write_text(screwdem.toml_dumps(TINY_FEEDER))
    result = screwdem.range("A", out=tmp_path / "range", base=base, duration=0.1, low=0, high=40,
                            resolution=40, no_confirm=True, threads=1)
    assert result["done"] and result["screw"] == "A"
    probes = {p["cohesion"]: p["regime"] for p in result["probes"]}
    assert set(probes) == {0.0, 40.0}
    sweep = screwdem.open_sweep(tmp_path / "range")
    assert sweep.parameters == ["cohesion"] and sweep.key_paths == {"cohesion": "contact.cohesion"}
    for _, row in sweep.results.iterrows():
        assert probes[row["cohesion"]] == screwdem.open_run(tmp_path / "range" / row["folder"]).judgement["regime"]


def test_ctrl_c_stops_the_run_cleanly_with_a_checkpoint(tmp_path):
    """A KeyboardInterrupt while the tool runs: it gets SIGINT, writes its
    checkpoint and summary, and the KeyboardInterrupt goes on."""
    scene = copy.deepcopy(TINY_FEEDER)
    scene["run"]["duration"] = 5.0  # minutes of wall time: the interrupt comes long before its end
    out = tmp_path / "stopped"

    def interrupt_once_running():
        while not (out / "tiny-feeder.h5").exists():
            time.sleep(0.05)
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt_once_running, daemon=True).start()
    with pytest.raises(KeyboardInterrupt):
        screwdem.run(scene, out=out)
    summary = screwdem.open_run(out).summary
    assert summary["status"] == "interrupted"
    assert (out / "checkpoint.h5").is_file()


def test_a_sweep_s_default_folder_is_the_tool_s(tmp_path):
    from screwdem.commands import _sweep_out
    named = tmp_path / "named.toml"
    named.write_text('[sweep]\nname = "study"\n')
    assert _sweep_out(named) == screwdem.commands.Path("study-sweep")
    (tmp_path / "given.toml").write_text('[sweep]\noutput = "runs/here"\n')
    assert str(_sweep_out(tmp_path / "given.toml")) == "runs/here"
    (tmp_path / "bare.toml").write_text('[parameters]\n"feeder.rpm" = [300]\n')
    assert str(_sweep_out(tmp_path / "bare.toml")) == "bare-sweep"


def test_keyword_options_become_the_tool_s_flags():
    from screwdem.commands import _options
    assert _options({"threads": 2, "no_confirm": True, "quiet": False, "from_": "bed/settled.h5", "jobs": None,
                     "set": ["a=1", "b=2"]}) == ["--threads", "2", "--no-confirm", "--from", "bed/settled.h5",
                                                 "--set", "a=1", "--set", "b=2"]

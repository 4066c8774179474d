"""Safe writes and the output-folder policy (sabotsep.files): whole files or
none, modes from the umask, no device or fifo replaced, one line on a full
disk, a locked folder, and --force removing only the previous outputs."""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from sabotsep import files
from sabotsep.files import (
    LOCK_FILE,
    MANIFEST_FILE,
    InputFileError,
    OutputError,
    OutputFolder,
    OutputRefused,
    read_text,
    record_files,
    replacing,
    write_text,
)


def test_a_write_replaces_the_file_whole_and_leaves_no_temporary(tmp_path):
    target = tmp_path / "a.txt"
    target.write_text("old")
    write_text(target, "new")
    assert target.read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]


def test_a_failing_writer_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "a.csv"
    target.write_text("old")
    with pytest.raises(RuntimeError), replacing(target) as tmp:
        tmp.write_text("half")
        raise RuntimeError("writer failed")
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv"]


def test_the_temporary_keeps_the_suffix_so_writers_choose_the_format(tmp_path):
    with replacing(tmp_path / "figure.png") as tmp:
        assert tmp.suffix == ".png" and tmp.parent == tmp_path and tmp.name.startswith(".")
        tmp.write_bytes(b"png")


@pytest.mark.parametrize("mask", [0o022, 0o077, 0o002])
def test_modes_follow_the_umask(tmp_path, mask):
    old = os.umask(mask)
    try:
        write_text(tmp_path / "f.toml", "x = 1\n")
    finally:
        os.umask(old)
    assert (tmp_path / "f.toml").stat().st_mode & 0o777 == 0o666 & ~mask


def test_a_fifo_or_a_device_is_refused_not_replaced(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(OutputRefused, match="not a regular file"):
        write_text(fifo, "x")
    assert fifo.is_fifo()
    with pytest.raises(OutputRefused, match="not a regular file"):
        write_text("/dev/null", "x")
    assert Path("/dev/null").is_char_device()
    with pytest.raises(OutputRefused, match="a folder"):
        write_text(tmp_path, "x")


def test_a_symbolic_link_is_followed_and_kept(tmp_path):
    real = tmp_path / "real.txt"
    real.write_text("old")
    link = tmp_path / "link.txt"
    link.symlink_to(real)
    write_text(link, "new")
    assert link.is_symlink() and real.read_text() == "new"


def test_a_full_disk_is_one_line_and_no_partial_file(tmp_path, monkeypatch):
    """ENOSPC simulated (mounting a small tmpfs needs privileges the suite
    does not assume; test_full_tmpfs below uses one when it can)."""
    target = tmp_path / "trajectory.csv"

    def full(self, data):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(Path, "write_bytes", full)
    with pytest.raises(OutputError) as err:
        files.write_bytes(target, b"x" * 100)
    assert str(err.value) == f"cannot write {target}: No space left on device"
    assert list(tmp_path.iterdir()) == []


def _tmpfs(path: Path) -> bool:
    path.mkdir()
    done = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(path)], capture_output=True
    )
    return done.returncode == 0


def test_full_tmpfs(tmp_path):
    """A real full disk: a 64 kB tmpfs, where the machine allows mounting one."""
    small = tmp_path / "small"
    if not _tmpfs(small):
        pytest.skip("cannot mount a tmpfs here (needs root); ENOSPC is simulated above")
    try:
        with pytest.raises(OutputError, match="No space left on device"):
            files.write_bytes(small / "big.csv", b"x" * 200_000)
        assert list(small.iterdir()) == []
    finally:
        subprocess.run(["umount", str(small)], check=False)


def test_a_kill_during_a_write_leaves_no_truncated_file(tmp_path):
    """A writer killed mid-write: the target is the old content, never a part."""
    target = tmp_path / "samples.csv"
    target.write_text("old,complete\n")
    script = textwrap.dedent(
        f"""
        import sys, time
        from sabotsep.files import replacing
        with replacing({str(target)!r}) as tmp:
            with open(tmp, "w") as f:
                f.write("partial" * 1000)
                f.flush()
                print("writing", flush=True)
                time.sleep(60)
        """
    )
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "writing"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert target.read_text() == "old,complete\n"


def test_read_text_accepts_a_bom_and_names_a_bad_byte(tmp_path):
    good = tmp_path / "bom.toml"
    good.write_bytes(b"\xef\xbb\xbfa = 1\n")
    assert read_text(good) == "a = 1\n"
    bad = tmp_path / "latin1.csv"
    bad.write_bytes(b"x [m]\n1.0\n\xe9\n")
    with pytest.raises(InputFileError, match=r"latin1.csv: not UTF-8 text: byte 0xe9 at offset 10"):
        read_text(bad)
    with pytest.raises(InputFileError, match="cannot read"):
        read_text(tmp_path / "missing.csv")
    with pytest.raises(InputFileError, match="is a folder"):
        read_text(tmp_path)


# ------------------------------------------------------------- the folder policy


def test_a_folder_with_files_is_refused_unless_forced(tmp_path):
    out = tmp_path / "run"
    with OutputFolder(out, "run"):
        write_text(out / "trajectory.csv", "a")
        write_text(out / "trajectory.png", "b")
    with pytest.raises(OutputRefused, match="holds 2 file"):
        with OutputFolder(out, "run"):
            pass
    (out / "notes.txt").write_text("mine")
    with OutputFolder(out, "run", force=True):  # the new run writes no png
        write_text(out / "trajectory.csv", "c")
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted([LOCK_FILE, MANIFEST_FILE, "notes.txt", "trajectory.csv"])
    manifest = json.loads((out / MANIFEST_FILE).read_text())
    assert manifest["files"] == {"trajectory.csv": "run"}


def test_a_forced_write_removes_subfolders_it_emptied_and_keeps_the_users(tmp_path):
    out = tmp_path / "study"
    with OutputFolder(out, "sweep"):
        write_text(out / "chunks" / "chunk-000000.arrow", "a")
    (out / "mine").mkdir()
    (out / "mine" / "keep.txt").write_text("k")
    with OutputFolder(out, "sweep", force=True):
        pass
    assert not (out / "chunks").exists()
    assert (out / "mine" / "keep.txt").read_text() == "k"


def test_files_listed_by_a_pattern_cost_one_manifest_entry_and_go_when_forced(
    tmp_path, monkeypatch
):
    out = tmp_path / "study"
    writes = []
    real = OutputFolder._write_manifest
    monkeypatch.setattr(OutputFolder, "_write_manifest", lambda f: writes.append(1) or real(f))
    with OutputFolder(out, "montecarlo"):
        record_files(out / "chunks" / "chunk-*.arrow")
        for i in range(50):
            write_text(out / "chunks" / f"chunk-{i:06d}.arrow", "a")
        write_text(out / "study.json", "{}")
    # one write for the pattern, one for study.json: not one per chunk
    assert len(writes) == 2
    manifest = json.loads((out / MANIFEST_FILE).read_text())
    assert manifest["files"] == {"chunks/chunk-*.arrow": "montecarlo", "study.json": "montecarlo"}
    (out / "chunks" / "mine.txt").write_text("k")
    with OutputFolder(out, "montecarlo", force=True):
        pass
    assert sorted(p.name for p in (out / "chunks").iterdir()) == ["mine.txt"]
    assert not (out / "study.json").exists()


def test_an_existing_file_as_the_folder_is_refused(tmp_path):
    (tmp_path / "f").write_text("x")
    with pytest.raises(OutputRefused, match="is a file, not a folder"):
        OutputFolder(tmp_path / "f", "run").check()


def test_view_adds_to_a_run_folder_and_replaces_only_its_own(tmp_path):
    out = tmp_path / "run"
    with OutputFolder(out, "run"):
        write_text(out / "trajectory.csv", "a")
    adds = ("view.html", "plate_*.png")
    with OutputFolder(out, "view", adds=adds):
        write_text(out / "view.html", "v1")
    with pytest.raises(OutputRefused, match="view.html"):
        with OutputFolder(out, "view", adds=adds):
            pass
    with OutputFolder(out, "view", adds=adds, force=True):
        write_text(out / "view.html", "v2")
    assert (out / "trajectory.csv").read_text() == "a"
    # a forced run replaces the stale view with the rest
    with OutputFolder(out, "run", force=True):
        write_text(out / "trajectory.csv", "b")
    assert not (out / "view.html").exists()


def test_a_second_writer_is_refused_while_the_first_holds_the_folder(tmp_path):
    out = tmp_path / "busy"
    script = textwrap.dedent(
        f"""
        import time
        from sabotsep.files import OutputFolder
        with OutputFolder({str(out)!r}, "run"):
            print("locked", flush=True)
            time.sleep(60)
        """
    )
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "locked"
        with pytest.raises(
            OutputRefused, match=f"in use by another sabotsep command .pid {proc.pid}"
        ):
            with OutputFolder(out, "run", force=True):
                pass
        with pytest.raises(OutputRefused, match="in use"):
            OutputFolder(out, "run", force=True).check()
    finally:
        proc.kill()
        proc.wait()
    with OutputFolder(out, "run", force=True):  # the lock went with the process
        pass

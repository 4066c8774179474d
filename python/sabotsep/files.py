"""Reading input text, writing output files safely, and the one policy for
output folders.

`read_text` reads every text input (cases, decks, measurement files,
perturbation files): a UTF-8 byte-order mark is accepted, and text that is
not UTF-8 is refused naming the file and the byte offset.

Every file sabotsep writes goes through `replacing` (or `write_text` /
`write_bytes` on top of it): the content is written to a hidden temporary
name in the target's own folder and renamed into place, so a reader never
sees half a file, a kill leaves the old file or none, and a full disk leaves
no partial file and a one-line message. Targets that are not regular files
(devices, fifos, folders) are refused; modes follow the umask.

`OutputFolder` is the folder policy of the commands that write a folder
(`run`, `sweep`, `montecarlo`, `view`, `report`, ...): the folder is locked
while the command writes (a second command writing it is refused), a folder
that already holds files is refused unless forced (or resumed), and a forced
write first removes what the previous command listed in the folder's
manifest, never any other file. A store of many files (a study's chunks)
is listed by one pattern entry (`record_files`), so the manifest is
written once for them, not once per file.
"""

from __future__ import annotations

import errno
import fcntl
import fnmatch
import json
import os
import stat
import tempfile
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

LOCK_FILE = ".sabotsep.lock"
MANIFEST_FILE = ".sabotsep-outputs.json"
# Files the policy itself keeps in a folder: never a reason to refuse it.
HOUSEKEEPING = (LOCK_FILE, MANIFEST_FILE)
MANIFEST_STUDY = "study.json"  # a study's definition: such a folder can be resumed


class InputFileError(ValueError):
    """An input file that cannot be read as text (names the file and why)."""


def read_text(path: str | Path) -> str:
    """A UTF-8 text file (a leading byte-order mark dropped), or InputFileError."""
    try:
        data = Path(path).read_bytes()
    except IsADirectoryError:
        raise InputFileError(f"{path}: is a folder, not a file") from None
    except OSError as err:
        raise InputFileError(f"{path}: cannot read: {_why(err)}") from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        bom = 3 if data.startswith(b"\xef\xbb\xbf") else 0
        offset = err.start + bom
        line = data[:offset].count(b"\n") + 1
        raise InputFileError(
            f"{path}: not UTF-8 text: byte 0x{data[offset]:02x} at offset {offset} "
            f"(line {line}); save the file as UTF-8"
        ) from None


class OutputError(OSError):
    """A write that failed (full disk, permissions): the command failed."""


class OutputRefused(ValueError):
    """An output target that cannot be used as given: the command is refused."""


_umask_lock = threading.Lock()


def _file_mode() -> int:
    """0666 less the umask, as `open()` would create a file (mkstemp makes 0600)."""
    with _umask_lock:
        mask = os.umask(0o022)
        os.umask(mask)
    return 0o666 & ~mask


def _why(err: OSError) -> str:
    return os.strerror(err.errno) if err.errno else str(err)


def check_target(path: str | Path) -> Path:
    """The file `path` names, ready to be replaced: symbolic links followed, an
    existing target a regular file, the folder existing (created if needed)."""
    target = Path(path).resolve()
    if target.exists() and not stat.S_ISREG(target.stat().st_mode):
        kind = "a folder" if target.is_dir() else "not a regular file (a device or fifo?)"
        raise OutputRefused(f"cannot write {path}: it is {kind}")
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise OutputRefused(f"cannot write {path}: {target.parent} is not a folder") from None
    except OSError as err:
        raise OutputError(f"cannot write {path}: {_why(err)}") from None
    return target


@contextmanager
def replacing(path: str | Path) -> Iterator[Path]:
    """A temporary path to write `path`'s new content to (same folder, same
    suffix, so writers that choose a format by suffix still do); renamed onto
    `path` when the block ends without error, removed otherwise."""
    target = check_target(path)
    try:
        fd, name = tempfile.mkstemp(
            prefix=f".{target.stem}.", suffix=target.suffix, dir=target.parent
        )
    except OSError as err:
        raise OutputError(f"cannot write {path}: {_why(err)}") from None
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        with open(tmp, "rb+") as handle:  # on disk before the rename makes it visible
            os.fsync(handle.fileno())
        os.chmod(tmp, _file_mode())
        os.replace(tmp, target)
    except BaseException as err:
        tmp.unlink(missing_ok=True)
        if isinstance(err, OSError) and not isinstance(err, OutputError):
            raise OutputError(f"cannot write {path}: {_why(err)}") from None
        raise
    _record(target)


def write_bytes(path: str | Path, data: bytes) -> Path:
    with replacing(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def write_text(path: str | Path, text: str) -> Path:
    """UTF-8 text, newlines as given."""
    return write_bytes(path, text.encode("utf-8"))


# ------------------------------------------------------------- output folders


@dataclass(frozen=True)
class FolderOptions:
    """How messages about an output folder name the options that settle it:
    the command line's flags, or the Python functions' arguments."""

    out: str = "--out"
    force: str = "--force"
    resume: str = "--resume"


COMMAND_LINE = FolderOptions()
PYTHON = FolderOptions(out="out folder", force="overwrite=True", resume="resume=True")

_active: dict[Path, OutputFolder] = {}


def _record(target: Path) -> None:
    for folder in _active.values():
        if folder.path in target.parents:
            folder.record(target)
            return


def record_files(pattern: Path) -> None:
    """List every file matching `pattern` (a glob on a file name, e.g.
    DIR/chunks/chunk-*.arrow) as the writing command's, in one manifest
    entry: a store of thousands of files (a study's chunks) writes the
    manifest once, not once per file (that was quadratic in the files)."""
    _record(pattern.parent.resolve() / pattern.name)


def _is_pattern(name: str) -> bool:
    return "*" in name  # no file sabotsep writes has a * in its name


class OutputFolder:
    """A folder one command writes (see the module's docstring).

    `command` tags the manifest's entries. A command that writes its own
    folder (`run`, `report`, ...) is refused over any file and, forced,
    removes every file the manifest lists. A command that adds to another's
    folder (`view` writes beside a run's outputs) names its own outputs by
    glob (`adds`): it is refused only over those and, forced, removes only
    the manifest's entries of its own command."""

    def __init__(
        self,
        path: str | Path,
        command: str,
        force: bool = False,
        resume: bool = False,
        option: str | None = None,
        adds: tuple[str, ...] = (),
        options: FolderOptions = COMMAND_LINE,
    ) -> None:
        self.given = Path(path)
        self.path = Path(path).resolve()
        self.command = command
        self.force, self.resume = force, resume
        self.option = option if option is not None else options.out
        self.options = options
        self.adds = adds
        self.entries: dict[str, str] = {}
        self._fd: int | None = None
        self._nested = False

    # ---- the policy

    def check(self) -> None:
        """Refuse now what entering would refuse, touching nothing: lets a
        command fail before its work rather than after."""
        if self.path in _active:
            return
        if self.path.exists() and not self.path.is_dir():
            raise OutputRefused(f"{self.option} {self.given}: is a file, not a folder")
        if not self.path.is_dir():
            return
        self.entries = self._read_manifest()
        self._refuse_if_used(self._present())
        lock = self.path / LOCK_FILE
        if lock.exists():
            self._lock(create=False)
            self._unlock()

    def __enter__(self) -> OutputFolder:
        if self.path in _active:  # the same command writing in steps (run --view)
            self._nested = True
            return _active[self.path]
        if self.path.exists() and not self.path.is_dir():
            raise OutputRefused(f"{self.option} {self.given}: is a file, not a folder")
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise OutputError(
                f"{self.option} {self.given}: cannot create it: {_why(err)}"
            ) from None
        self._lock()
        try:
            self.entries = self._read_manifest()
            self._apply_policy()
        except BaseException:
            self._unlock()
            raise
        _active[self.path] = self
        return self

    def __exit__(self, *exc: object) -> None:
        if self._nested:
            return
        _active.pop(self.path, None)
        self._unlock()

    def _present(self) -> list[str]:
        """The files that make this folder 'in use' for this command."""
        present = [p for p in self._files() if p not in HOUSEKEEPING]
        if self.adds:  # refused only over this command's own earlier outputs
            present = [p for p in present if self._is_own(p)]
        return present

    def _resumes(self, present: list[str]) -> bool:
        """Resuming continues a study the folder holds; any other files refuse it."""
        return self.resume and MANIFEST_STUDY in present

    def _refuse_if_used(self, present: list[str]) -> None:
        if not present or self._resumes(present) or self.force:
            return
        shown = ", ".join(sorted(present)[:3]) + (", ..." if len(present) > 3 else "")
        o = self.options
        resume = f", {o.resume} to continue a stopped study" if MANIFEST_STUDY in present else ""
        raise OutputRefused(
            f"{self.option} {self.given}: holds {len(present)} file(s) already ({shown}); "
            f"pass {o.force} to replace what the previous command wrote there{resume}, "
            "or choose another folder"
        )

    def _apply_policy(self) -> None:
        present = self._present()
        self._refuse_if_used(present)
        if not present or self._resumes(present):
            return
        files = self._files()
        for name, command in list(self.entries.items()):
            if self.adds and command != self.command:
                continue
            matched = (
                [f for f in files if fnmatch.fnmatch(f, name)] if _is_pattern(name) else [name]
            )
            for listed in matched:
                (self.path / listed).unlink(missing_ok=True)
                self._prune(self.path / listed)
            del self.entries[name]
        self._write_manifest()

    def _listed(self, name: str) -> str | None:
        """The command the manifest lists `name` under, by name or by a
        pattern entry (`record_files`)."""
        if name in self.entries:
            return self.entries[name]
        for pattern, command in self.entries.items():
            if _is_pattern(pattern) and fnmatch.fnmatch(name, pattern):
                return command
        return None

    def _is_own(self, name: str) -> bool:
        listed = self._listed(name)
        if listed is not None:
            return listed == self.command
        return any(fnmatch.fnmatch(name, pattern) for pattern in self.adds)

    def _files(self) -> list[str]:
        return [str(p.relative_to(self.path)) for p in self.path.rglob("*") if not p.is_dir()]

    def _prune(self, removed: Path) -> None:
        """Remove the folders a removed file leaves empty, up to (not) this folder."""
        parent = removed.parent
        while parent != self.path and self.path in parent.parents:
            try:
                parent.rmdir()
            except OSError:
                return
            parent = parent.parent

    # ---- the manifest

    def record(self, target: Path) -> None:
        name = str(target.relative_to(self.path))
        if name in HOUSEKEEPING or self._listed(name) == self.command:
            return
        self.entries[name] = self.command
        self._write_manifest()

    def _read_manifest(self) -> dict[str, str]:
        try:
            data = json.loads((self.path / MANIFEST_FILE).read_text(encoding="utf-8"))
            return {str(k): str(v) for k, v in data.get("files", {}).items()}
        except (OSError, ValueError, AttributeError):
            return {}

    def _write_manifest(self) -> None:
        text = json.dumps({"written_by": "sabotsep", "files": self.entries}, indent=1)
        write_text(self.path / MANIFEST_FILE, text + "\n")

    # ---- the lock

    def _lock(self, create: bool = True) -> None:
        flags = os.O_RDWR | (os.O_CREAT if create else 0)
        try:
            fd = os.open(self.path / LOCK_FILE, flags, _file_mode())
        except FileNotFoundError:  # checked only, and the holder has just finished
            return
        except OSError as err:
            raise OutputError(f"{self.option} {self.given}: cannot lock: {_why(err)}") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as err:
            holder = os.read(fd, 32).decode(errors="replace").strip() or "unknown"
            os.close(fd)
            if err.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                raise OutputRefused(
                    f"{self.option} {self.given}: in use by another sabotsep command "
                    f"(pid {holder}); wait for it to finish or choose another folder"
                ) from None
            raise OutputError(f"{self.option} {self.given}: cannot lock: {_why(err)}") from None
        if create:
            os.ftruncate(fd, 0)
            os.write(fd, f"{os.getpid()}\n".encode())
        self._fd = fd

    def _unlock(self) -> None:
        if self._fd is not None:
            os.close(self._fd)  # closing releases the lock
            self._fd = None


def save_figure(figure: Any, path: str | Path, **savefig: Any) -> Path:
    """`figure.savefig(path, **savefig)` through `replacing` (the format follows the suffix)."""
    with replacing(path) as tmp:
        figure.savefig(tmp, **savefig)
    return Path(path)

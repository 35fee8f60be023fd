"""Output safety: nothing is written unless everything can be, and no file is harmed.

Every command names its outputs up front (`Output`: the option, the path as
given, the kind of content).  `check_outputs` looks at all of them before
anything runs and refuses, with a one-line `InputError`:

- a path that exists and is not a regular file (a folder, a device such as
  /dev/null or /dev/zero, a FIFO, a socket) -- such a path is never opened;
- an existing file that holds something other than this program's output of
  the same kind (the kind is told from the first `SNIFF_BYTES` bytes only),
  or that is read-only;
- a file in a folder that does not exist or where no file can be made (tried);
- two outputs onto one file, or an output onto one of the run's inputs.

``-`` is standard output, for the text kinds (CSV, JSON, TOML, printouts).
A symbolic link is followed: the new file replaces the link's target, written
next to it, so the link stays and no rename crosses a file system.

`write_outputs` then makes every output's content first and writes them
after, each atomically (a temporary file beside the target, then a rename):
an error while making any output leaves every file as it was, and one that
stops a write (a full disk) leaves that file as it was and says so in one line.  A new file
gets the ordinary mode (0666 less the umask); a replaced file keeps its mode.
"""

from __future__ import annotations

import os
import re
import stat
import sys
import tempfile
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from reference.core import InputError

FORMAT_TAG = "crash-sandbox"
"""Key that marks a JSON file as written by this program (its first key)."""

SCENE_HEADER = "# crash-sandbox scene"
"""How a scene file this program writes begins (``crash-sandbox play``'s ``w``)."""

STDOUT = "-"
SNIFF_BYTES = 4096
"""How much of an existing file is read to tell what it holds."""

_SIGNATURES: dict[str, Callable[[bytes], bool]] = {
    "gif": lambda head: head.startswith((b"GIF87a", b"GIF89a")),
    "png": lambda head: head.startswith(b"\x89PNG\r\n\x1a\n"),
    "parquet": lambda head: head.startswith(b"PAR1"),
    "json": lambda head: re.match(rb'\s*\{\s*"' + FORMAT_TAG.encode() + rb'"\s*:', head) is not None,
    "csv": lambda head: re.match(rb"(time_s|run|case|control_deflection)(,[A-Za-z0-9_.-]+)+\r?\n",
                                 head) is not None,  # columns: names (letters, digits, _ -) and dotted keys
    "crush": lambda head: head.startswith(b"[crush]\n"),
    "scene": lambda head: head.startswith(SCENE_HEADER.encode()),
    "text": lambda head: re.match(rb"(VEHICLE COLLISION SIMULATION|MODE \S+  METHOD |DELTA T= )",
                                  head) is not None,
    "html": lambda head: head.startswith(b'<!doctype html><html lang="en"><head><meta name="generator" '
                                         b'content="crash-sandbox">'),
}
"""How each kind of output this program writes begins: the kind check knows only these."""
KIND_NAMES = {"gif": "a GIF animation", "png": "a PNG image", "parquet": "a Parquet table",
              "json": "crash-sandbox JSON",
              "csv": "crash-sandbox CSV", "crush": "a crush curve (TOML)", "scene": "a scene (TOML)",
              "text": "a printout", "html": "a crash-sandbox HTML report"}
TEXT_KINDS = frozenset({"json", "csv", "crush", "text", "html"})
"""Kinds that may go to standard output (``-``)."""


@dataclass(frozen=True)
class Output:
    """One output of a run: the option that names it, the path as given (None: not asked
    for; ``-``: standard output) and the kind of content (a key of `KIND_NAMES`)."""

    option: str
    path: str | os.PathLike | None
    kind: str


@dataclass(frozen=True)
class Target:
    """A checked output: where the bytes go (None: standard output) and the file mode."""

    output: Output
    path: Path | None
    mode: int


def sniff_kind(path: str | os.PathLike) -> str | None:
    """What an existing regular file holds, from its first bytes: a key of `KIND_NAMES`,
    "other", or None if it is empty.  The caller has made sure it is a regular file."""
    with open(path, "rb") as fh:
        head = fh.read(SNIFF_BYTES)
    if not head:
        return None
    return next((kind for kind, match in _SIGNATURES.items() if match(head)), "other")


def _describe(mode: int) -> str:
    for test, name in ((stat.S_ISREG, "a file"), (stat.S_ISLNK, "a symbolic link"), (stat.S_ISDIR, "a folder"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a regular file"


def ordinary_mode() -> int:
    """The mode a new file gets from open(): 0666 less the process's umask."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def stat_or_none(path: str | os.PathLike, where: str, *, follow: bool = True) -> os.stat_result | None:
    """The status of `path` (of a link's target, if `follow`); None where nothing is there.  A path that
    cannot be looked at (a folder above it that the user may not search) is refused in one
    line, naming `where`."""
    try:
        return os.stat(path, follow_symlinks=follow)
    except (FileNotFoundError, NotADirectoryError):
        return None
    except OSError as exc:
        raise InputError(f"{where}: cannot be examined ({exc.strerror})") from None


def check_output_folder(path: str | os.PathLike, where: str, *, whole: bool = False) -> bool:
    """That files can be written into the folder `path`: an existing folder, or a new name in
    a folder where a file can be made.  Returns whether it exists.  A folder written `whole`
    (made beside it, then moved into place) must be new or empty, and not a symbolic link."""
    info = stat_or_none(path, where, follow=not whole)
    if info is None or whole:
        check_writable_folder(Path(os.path.realpath(path)).parent, where)
    if info is None:
        return False
    if stat.S_ISLNK(info.st_mode):
        raise InputError(f"{where}: is a symbolic link; give a new or empty folder")
    if not stat.S_ISDIR(info.st_mode):
        raise InputError(f"{where}: is {_describe(info.st_mode)}, not a folder; give a folder or a new name")
    if whole:
        try:
            with os.scandir(path) as entries:
                found = next(entries, None)
        except OSError as exc:
            raise InputError(f"{where}: cannot be read ({exc.strerror})") from None
        if found is not None:
            raise InputError(f"{where}: the folder is not empty; give a new or empty folder (nothing is "
                             "overwritten)")
    return True


def check_writable_folder(folder: Path, where: str) -> None:
    """That `folder` exists and a file can be made in it, by making one and removing it:
    permissions alone do not tell (root passes them on a read-only mount, /proc or /sys)."""
    info = stat_or_none(folder, where)
    if info is None or not stat.S_ISDIR(info.st_mode):
        raise InputError(f"{where}: folder {folder} does not exist")
    try:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".crash-sandbox-probe.", suffix=".tmp")
    except OSError as exc:
        raise InputError(f"{where}: folder {folder} is not writable ({exc.strerror})") from None
    os.close(fd)
    os.unlink(tmp)


def _check_one(out: Output, protected: set[Path]) -> Target:
    where = f"{out.option} {out.path}"
    if str(out.path) == STDOUT:
        if out.kind not in TEXT_KINDS:
            raise InputError(f"{out.option} -: {KIND_NAMES[out.kind]} cannot go to standard output; "
                             "give a file name")
        return Target(out, None, 0)
    real = Path(os.path.realpath(out.path))
    if real in protected:
        raise InputError(f"{where}: that is an input of this run; choose another file")
    check_writable_folder(real.parent, where)
    info = stat_or_none(real, where)
    if info is None:
        return Target(out, real, ordinary_mode())
    if not stat.S_ISREG(info.st_mode):
        raise InputError(f"{where}: is {_describe(info.st_mode)}; an output must be a regular file "
                         "or a new name" + (" (or - for standard output)" if out.kind in TEXT_KINDS else ""))
    if not info.st_mode & 0o222 or not os.access(real, os.W_OK):
        raise InputError(f"{where}: the file is read-only; refusing to replace it")
    try:
        found = sniff_kind(real)
    except OSError as exc:
        raise InputError(f"{where}: cannot be read ({exc.strerror})") from None
    if found is not None and found != out.kind:
        what = f"{KIND_NAMES[found]} ({found})" if found in KIND_NAMES else "content crash-sandbox did not write"
        raise InputError(f"{where}: refusing to overwrite a file that holds {what}, not "
                         f"{KIND_NAMES[out.kind]}; choose another name or remove it")
    return Target(out, real, stat.S_IMODE(info.st_mode))


def check_outputs(outputs: Iterable[Output | tuple], inputs: Iterable[str | os.PathLike] = ()
                  ) -> list[Target]:
    """Check every output before anything runs or is created (see the module docstring).

    Parameters
    ----------
    outputs : iterable of Output, or (option, path, kind) tuples
        Outputs whose path is None are left out.
    inputs : iterable of paths
        Files the run reads, which no output may replace.

    Returns
    -------
    list of Target
        The outputs that were asked for, in order.
    """
    protected = {Path(os.path.realpath(p)) for p in inputs if p is not None and str(p) != STDOUT}
    targets: list[Target] = []
    seen: dict[Path | None, str] = {}
    for out in outputs:
        out = out if isinstance(out, Output) else Output(*out)
        if out.path is None or str(out.path) == "":
            continue
        target = _check_one(out, protected)
        if target.path in seen:
            other = seen[target.path]
            what = "standard output" if target.path is None else "the same file"
            raise InputError(f"{out.option} {out.path}: {what} is also given to {other}")
        seen[target.path] = out.option
        targets.append(target)
    return targets


def to_stdout(targets: Sequence[Target]) -> bool:
    """Whether one of the outputs goes to standard output (then the printout is left out)."""
    return any(t.path is None for t in targets)


def write_outputs(jobs: Iterable[tuple[Target, Callable[[], bytes | str | Iterable[str]]]]) -> None:
    """Make every output's content, then write each: atomically to its file, or to standard
    output.  `jobs` pairs each checked `Target` with a function making its content."""
    made = [(target, make()) for target, make in jobs]
    for target, data in made:
        if target.path is None:
            _write_stream(data)
            continue
        try:
            write_atomic(target.path, data, mode=target.mode)
        except OSError as exc:  # a disk filled, a folder gone since the check: the file is as it was
            raise InputError(f"{target.output.option} {target.output.path}: cannot be written "
                             f"({exc.strerror or exc})") from None


def _pieces(data: bytes | str | Iterable[str]) -> Iterable[bytes | str]:
    return [data] if isinstance(data, (bytes, str)) else data


def _write_stream(data) -> None:
    out = sys.stdout
    for piece in _pieces(data):
        if isinstance(piece, bytes):
            out.flush()
            out.buffer.write(piece)
        else:
            out.write(piece)
    out.flush()


def write_atomic(path: str | os.PathLike, data: bytes | str | Iterable[str], *,
                 mode: int | None = None) -> None:
    """Write `data` (bytes, text, or text in pieces, for a file too large to hold at once)
    to `path` all at once: a temporary file beside the real target (a symbolic link is
    followed), then an atomic rename.  The file gets `mode`, by default the existing
    file's or, for a new file, the ordinary one (0666 less the umask)."""
    real = Path(os.path.realpath(path))
    if mode is None:
        try:
            mode = stat.S_IMODE(os.stat(real).st_mode)
        except FileNotFoundError:
            mode = ordinary_mode()
    fd, tmp = tempfile.mkstemp(dir=real.parent, prefix=f".{real.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            for piece in _pieces(data):
                fh.write(piece.encode("utf-8") if isinstance(piece, str) else piece)
            fh.flush()
            os.fchmod(fh.fileno(), mode)
            os.fsync(fh.fileno())
        os.replace(tmp, real)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise

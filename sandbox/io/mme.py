"""A run as an ISO-MME data set (ISO/TS 13499): the folder crash-test tools read.

The set is a folder holding ``<TEST>.mme`` (the test's descriptors),
``Channel/<TEST>.chn`` (the list of channels) and one file per channel,
``Channel/<TEST>.001`` ...: its descriptors (16-character channel code,
unit, first sample time, sampling interval, sample count) then one sample a
line.  Each vehicle gives its CG's acceleration and velocity along its own x
(longitudinal) and y (lateral) axes, ``<k>0VEHC000000AC<X|Y><f>`` and ``VE``,
k its place in the run from 1 (ISO test objects 1-9); each occupant its
acceleration and velocity in its vehicle's axes at the chest, ``<k><p>CHST``
with p its seat (1, 2, ... in its vehicle).  The filter-class letter f is 0
(unfiltered) or the CFC the accelerations were filtered with (A 1000, B 600,
C 180, D 60).  Samples are at the integration step, in SI units (m/s**2,
m/s).  The report's frame is SAE J211's in the plane: x forward, y right.

References
----------
.. [1] ISO/TS 13499:2003, "Road vehicles -- Multimedia data exchange format
   for impact tests" (ISO-MME).
.. [2] SAE J211-1, "Instrumentation for Impact Test", sign convention.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from reference import units
from reference.core import InputError
from reference.severity.summary import cfc_filtered
from sandbox.io.safety import check_output_folder

FILTER_CLASS = {None: "0", 1000: "A", 600: "B", 180: "C", 60: "D"}
MAX_OBJECTS = 9
"""ISO test objects 1-9 are vehicles."""


def _channel(code: str, name: str, unit: str, t: np.ndarray, values: np.ndarray) -> str:
    lines = [f"Name of the channel         :{name}", f"Channel code                :{code}",
             "Laboratory channel code     :NOVALUE", "Customer channel code       :NOVALUE",
             f"Unit                        :{unit}", "Reference channel           :implicit",
             f"Time of first sample        :{float(t[0])!r}", f"Sampling interval           :{float(t[1] - t[0])!r}",
             "Bit resolution              :NOVALUE", f"Number of samples           :{len(values)}"]
    return "\n".join(lines) + "\n" + "\n".join(repr(float(v)) for v in values) + "\n"


def data_set(vehicles, occupants, *, test: str = "CRASHSANDBOX", title: str = "", cfc: int | None = None
             ) -> dict[str, str]:
    """The files of the data set (relative path -> text) for severity records
    (`reference.severity.summary`) with velocities."""
    if len(vehicles) > MAX_OBJECTS:
        raise InputError(f"--mme: {len(vehicles)} vehicles; valid: at most {MAX_OBJECTS} in an ISO-MME data set")
    f = FILTER_CLASS[cfc]
    accel, speed = units.M_PER_IN, units.m_s_from_in_s(1.0)
    channels = []

    for k, v in enumerate(vehicles, start=1):
        for axis, a, w in (("X", v.ax, v.vx), ("Y", v.ay, v.vy)):
            channels.append((f"{k}0VEHC000000AC{axis}{f}", f"{v.name} CG acceleration {axis}", "m/(s*s)", v.t,
                             cfc_filtered(v.t, a, cfc) * accel))
            channels.append((f"{k}0VEHC000000VE{axis}0", f"{v.name} CG velocity {axis}", "m/s", v.t, w * speed))
    seats: dict[int, int] = {}
    for o in occupants:
        seats[o.vehicle] = seats.get(o.vehicle, 0) + 1
        where = f"{o.vehicle + 1}{seats[o.vehicle]}CHST000000"
        for axis, a, w in (("X", o.ax, o.vx), ("Y", o.ay, o.vy)):
            channels.append((f"{where}AC{axis}{f}", f"{o.name} acceleration {axis}", "m/(s*s)", o.t,
                             cfc_filtered(o.t, a, cfc) * accel))
            channels.append((f"{where}VE{axis}0", f"{o.name} velocity {axis}", "m/s", o.t, w * speed))
    mme = [("Data format edition number", "1.6"), ("Laboratory name", "crash-sandbox"),
           ("Customer name", "NOVALUE"), ("Title", title or "crash-sandbox run"), ("Test number", test),
           ("Type of the test", "Simulation"), ("Number of test objects", str(len(vehicles)))]
    chn = [("Instrumentation standard", "ISO 6487" if cfc else "NOVALUE"),
           ("Number of channels", str(len(channels)))]
    chn += [(f"Name of channel {n:03d}", f"{code} / {name}") for n, (code, name, *_) in enumerate(channels, start=1)]
    files = {f"{test}.mme": "".join(f"{key:<28}:{value}\n" for key, value in mme),
             f"Channel/{test}.chn": "".join(f"{key:<28}:{value}\n" for key, value in chn)}
    for n, (code, name, unit, t, values) in enumerate(channels, start=1):
        files[f"Channel/{test}.{n:03d}"] = _channel(code, name, unit, t, values)
    return files


def check_folder(path: str | os.PathLike) -> Path:
    """Refuse, before a run, a --mme folder that exists and is not empty, or is not a folder."""
    check_output_folder(path, f"--mme {path}", whole=True)
    return Path(path)


def write_folder(path: str | os.PathLike, files: dict[str, str]) -> None:
    """Write the data set whole into a folder beside `path`, then move it into place."""
    path = check_folder(path)
    staging = Path(tempfile.mkdtemp(prefix=f".{path.name}.", dir=path.parent))
    try:
        for name, text in files.items():
            target = staging / name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(text, encoding="utf-8")
        os.chmod(staging, 0o777 & ~_umask())
        os.replace(staging, path)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask

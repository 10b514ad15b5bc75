"""The episode's chunk loop in C: session._run_chunk's steps without Python between them.

MuJoCo's own batched loop (``mujoco.rollout``) steps a model with controls fixed ahead, but the
position servo here is pybullet's POSITION_CONTROL, a bounded velocity constraint whose target
velocity depends on the joint's angle at each step (the rotor's velocity kp (q* - q) / h, see
world.py), and MuJoCo clamps an actuator's explicit force and drops its implicit derivative when
clamped (measured: a high-gain implicit PD with a force range turns into bang-bang), so no actuator
reproduces it. This loop does exactly what the Python loop does, step by step and operation by
operation (the same double arithmetic, compiled with ``-ffp-contract=off`` so no fused multiply-add
changes a rounding): set each rotor's velocity from the plan and the joint angle, apply the push
on its step, ``mj_step``, record the servo torques, the state row and the start-of-step sensors,
and stop one step after a fall or a trunk contact. Results are bit-identical to the Python loop
(tests/sim/test_mujoco_c_loop.py); the C call releases the GIL.

The source below is compiled once per MuJoCo version against the headers and library of the
installed ``mujoco`` package, into ``$XDG_CACHE_HOME/ppdw`` (``~/.cache/ppdw``), with gcc or cc.
Without a compiler (or with ``PPDW_MUJOCO_C_LOOP=0``) the session keeps its Python loop, which
gives the same results, slower; the reason is logged once.
"""

from __future__ import annotations

import ctypes
import hashlib
import logging
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import mujoco
import numpy as np

log = logging.getLogger(__name__)

SOURCE = r"""
#include <mujoco/mujoco.h>

/* session._run_chunk: run steps a+1 .. a+n; returns the number of steps run.
   rows: (steps + 1) x width doubles, [qpos | qvel | sensordata] per row (row k = state after step k,
   sensors of row k - 1 written after step k: mj_step's sensors are those of the step's start).
   plan: steps x nservo rotor velocities (kp q* / h + ...), tau: steps x nservo servo torques. */
int ppdw_run_chunk(const mjModel* m, mjData* d, int a, int n,
                   int nservo, const int* rotor, const int* angle, const double* plan, double kp_h,
                   int push_k, const double* push, int root,
                   double* rows, int width, double* tau,
                   int com_z, double fall_z, int ntouch, const int* touch) {
  int nq = m->nq, nv = m->nv, ns = m->nsensordata;
  for (int k = a + 1; k <= a + n; k++) {
    const double* row = plan + (long)(k - 1) * nservo;
    for (int i = 0; i < nservo; i++) {
      double feedback = kp_h * d->qpos[angle[i]];
      d->qvel[rotor[i]] = row[i] - feedback;
    }
    if (k == push_k) {
      for (int i = 0; i < 3; i++) d->xfrc_applied[6 * root + i] = push[i];
    }
    mj_step(m, d);
    if (k == push_k) {
      for (int i = 0; i < 3; i++) d->xfrc_applied[6 * root + i] = 0.0;
    }
    double* t = tau + (long)(k - 1) * nservo;
    for (int i = 0; i < nservo; i++) t[i] = -d->qfrc_constraint[rotor[i]];
    double* r = rows + (long)k * width;
    for (int i = 0; i < nq; i++) r[i] = d->qpos[i];
    for (int i = 0; i < nv; i++) r[nq + i] = d->qvel[i];
    double* s = rows + (long)(k - 1) * width + nq + nv;
    for (int i = 0; i < ns; i++) s[i] = d->sensordata[i];
    int ended = d->sensordata[com_z] < fall_z;
    for (int i = 0; !ended && i < ntouch; i++) ended = d->sensordata[touch[i]] > 0;
    if (ended) return k - a;
  }
  return n;
}
"""

_DOUBLE_P = ctypes.POINTER(ctypes.c_double)
_INT_P = ctypes.POINTER(ctypes.c_int)
_loaded: ctypes.CDLL | None = None
_failed: str | None = None


def _mujoco_dir() -> Path:
    return Path(mujoco.__file__).resolve().parent


def _library() -> Path:
    libs = sorted(_mujoco_dir().glob("libmujoco.so*"))
    if not libs:
        raise FileNotFoundError(f"no libmujoco.so in {_mujoco_dir()}")
    return libs[-1]


def _cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "ppdw"


def _compile(out: Path) -> None:
    """Compile SOURCE into the shared library ``out`` (atomically: a temp file, then a rename)."""
    compiler = os.environ.get("CC") or shutil.which("gcc") or shutil.which("cc")
    if compiler is None:
        raise FileNotFoundError("no C compiler (gcc or cc) on PATH")
    lib = _library()
    out.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=out.parent) as tmp:
        src, so = Path(tmp) / "chunk.c", Path(tmp) / "chunk.so"
        src.write_text(SOURCE)
        cmd = [compiler, "-O2", "-ffp-contract=off", "-fPIC", "-shared", "-I", str(_mujoco_dir() / "include"),
               str(src), "-o", str(so), "-L", str(lib.parent), f"-l:{lib.name}", f"-Wl,-rpath,{lib.parent}"]  # fmt: skip
        done = subprocess.run(cmd, capture_output=True, text=True, check=False)
        if done.returncode != 0:
            raise RuntimeError(f"{compiler} failed: {done.stderr.strip()[:500]}")
        os.replace(so, out)


def library() -> ctypes.CDLL | None:
    """The compiled chunk loop (built on first use, then cached), or None: use the Python loop."""
    global _loaded, _failed
    if _loaded is not None or _failed is not None:
        return _loaded
    if os.environ.get("PPDW_MUJOCO_C_LOOP", "1") == "0":
        _failed = "PPDW_MUJOCO_C_LOOP=0"
        return None
    try:
        key = hashlib.sha256((SOURCE + mujoco.__version__ + str(_library())).encode()).hexdigest()[:16]
        path = _cache_dir() / f"mujoco_chunk_{mujoco.__version__}_{key}.so"
        if not path.exists():
            _compile(path)
        lib = ctypes.CDLL(str(path))
        fn = lib.ppdw_run_chunk
        fn.restype = ctypes.c_int
        fn.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int, ctypes.c_int,
                       ctypes.c_int, _INT_P, _INT_P, _DOUBLE_P, ctypes.c_double,
                       ctypes.c_int, _DOUBLE_P, ctypes.c_int,
                       _DOUBLE_P, ctypes.c_int, _DOUBLE_P,
                       ctypes.c_int, ctypes.c_double, ctypes.c_int, _INT_P]  # fmt: skip
        _loaded = lib
    except (OSError, RuntimeError, subprocess.SubprocessError) as exc:
        _failed = str(exc)
        log.warning(
            "MuJoCo chunk loop in C unavailable (%s): the Python loop runs instead (same results)", exc
        )
    return _loaded


def unavailable_reason() -> str | None:
    """Why the C loop is not used (None: it is)."""
    library()
    return _failed


def _ints(values) -> np.ndarray:
    return np.ascontiguousarray(values, dtype=np.intc)


class ChunkRunner:
    """The C loop bound to one session's model, data, arrays and plan (arguments fixed per episode)."""

    def __init__(self, lib: ctypes.CDLL, session, servo_plan: np.ndarray) -> None:
        world, plan = session.world, session.plan
        m = world.model
        rows, tau = session.rows, session.tau
        if not (rows.flags.c_contiguous and tau.flags.c_contiguous):
            raise ValueError("the session's rows and torques must be C-contiguous")
        self._fn = lib.ppdw_run_chunk
        self._keep = []  # arrays whose pointers the call holds
        rotors, angles = _ints(world.rotor_vadr), _ints(world.servo_qadr)
        servo_plan = np.ascontiguousarray(servo_plan, dtype=np.float64)
        if servo_plan.ndim != 2 or servo_plan.shape[1] != len(rotors):
            raise ValueError(f"servo plan of shape {servo_plan.shape} for {len(rotors)} servos")
        push = np.ascontiguousarray(
            plan.push_force_n if plan.push_step > 0 else np.zeros(3), dtype=np.float64
        )
        touch = _ints(session.touch - (m.nq + m.nv))
        self._keep += [rotors, angles, servo_plan, push, touch, rows, tau]
        self._fixed_a = (ctypes.c_void_p(m._address), ctypes.c_void_p(world.data._address))
        self._fixed_b = (
            len(rotors), _ptr(rotors, _INT_P), _ptr(angles, _INT_P), _ptr(servo_plan, _DOUBLE_P),
            float(world.servo_kp_h), int(plan.push_step), _ptr(push, _DOUBLE_P), int(world.root_body),
            _ptr(rows, _DOUBLE_P), rows.shape[1], _ptr(tau, _DOUBLE_P), int(session.com.start + 2),
        )  # fmt: skip
        self._touch = (len(touch), _ptr(touch, _INT_P))

    def run(self, a: int, n: int, fall_z: float) -> int:
        """Steps a+1 .. a+n as session._run_chunk; the number of steps run."""
        return self._fn(*self._fixed_a, a, n, *self._fixed_b, float(fall_z), *self._touch)


def _ptr(array: np.ndarray, kind):
    return array.ctypes.data_as(kind)

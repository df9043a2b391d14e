"""Parquet schemas of every analysis output, declared in code (column, dtype, unit, description).

Every writer calls :func:`write_parquet` and every reader :func:`read_parquet`; both run
:func:`validate_frame`, so a missing column or a wrong dtype fails loudly with the column's name.
File-level facts (arm mode, seed, terrain, …) live in the Parquet key-value metadata under the key
``armswing`` as JSON (see :data:`EVAL_METADATA_KEYS`).

Axes (DEVELOPING.md): forward +y, lateral x, vertical +z.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from armswing.io import atomic_write
from armswing.modes import JOINTS, LEG_JOINTS, MODE_NAMES  # noqa: F401  (schema.JOINTS etc.)
from armswing.modes import arm_mode as get_arm_mode

ARM_MODES: tuple[str, ...] = MODE_NAMES
REWARD_TERMS: tuple[str, ...] = (
    "reward_duration", "reward_forward", "reward_lateral", "reward_vertical", "reward_power",
    "reward_arm_antiphase", "reward_arm_symmetry",
)
METADATA_KEY = b"armswing"
#: keys every evaluation rollout file carries in its Parquet metadata
EVAL_METADATA_KEYS: tuple[str, ...] = (
    "mode", "seed", "terrain", "terrain_seed", "horizon_steps", "control_dt_s", "total_mass_kg",
    "initial_z_m", "joints",
)

_DTYPE_KINDS = {"float64": "f", "int64": "i", "bool": "b", "string": "OUSTt"}


@dataclass(frozen=True)
class Column:
    """One declared column: ``dtype`` is one of float64, int64, bool, string."""

    name: str
    dtype: str
    unit: str
    description: str


@dataclass(frozen=True)
class Schema:
    name: str
    columns: tuple[Column, ...]

    @property
    def names(self) -> list[str]:
        return [c.name for c in self.columns]


def active_joints(arm_mode: str) -> tuple[str, ...]:
    """Joints with columns in an evaluation file: fixed mode has no shoulder columns (D-analysis-2)."""
    return get_arm_mode(arm_mode).joints


def eval_schema(arm_mode: str) -> Schema:
    """Schema of ``results/eval/{mode}/seed{seed}/{terrain}.parquet``: one row per control step."""
    f = "float64"
    cols = [
        Column("t_s", f, "s", "time at the end of the control step"),
        Column("x_m", f, "m", "torso lateral position"),
        Column("y_m", f, "m", "torso forward position"),
        Column("z_m", f, "m", "torso vertical position"),
        Column("vx_mps", f, "m/s", "torso lateral velocity"),
        Column("vy_mps", f, "m/s", "torso forward velocity"),
        Column("vz_mps", f, "m/s", "torso vertical velocity"),
        Column("roll_rad", f, "rad", "torso roll (about forward y)"),
        Column("pitch_rad", f, "rad", "torso pitch (about lateral x)"),
        Column("yaw_rad", f, "rad", "torso yaw (about vertical z)"),
    ]
    for j in active_joints(arm_mode):
        cols += [
            Column(f"q_{j}_rad", f, "rad", f"{j} joint angle"),
            Column(f"qd_{j}_radps", f, "rad/s", f"{j} joint angular velocity"),
            Column(f"tau_{j}_nm", f, "N*m", f"{j} applied joint torque"),
            Column(f"power_{j}_w", f, "W", f"{j} joint power tau*qd (signed)"),
        ]
    cols += [
        Column("contact_right", "bool", "-", "right foot touches the ground"),
        Column("contact_left", "bool", "-", "left foot touches the ground"),
        Column("force_right_n", f, "N", "right foot normal contact force"),
        Column("force_left_n", f, "N", "left foot normal contact force"),
        Column("free_moment_nm", f, "N*m", "vertical free moment of the ground reaction"),
        Column("angmom_z", f, "kg*m^2/s", "whole-body vertical angular momentum about the CoM"),
    ]
    cols += [Column(r, f, "-", f"weighted reward term {r}") for r in REWARD_TERMS]
    cols += [
        Column("reward", f, "-", "step reward (sum of the terms)"),
        Column("fell", "bool", "-", "True on the last row when the episode ended by a fall"),
    ]
    return Schema(f"eval_{arm_mode}", tuple(cols))


def _floats(names_units: list[tuple[str, str, str]]) -> list[Column]:
    return [Column(n, "float64", u, d) for n, u, d in names_units]


_ROLLOUT_KEYS = [
    Column("mode", "string", "-", "arm mode"),
    Column("seed", "int64", "-", "policy (training) seed"),
    Column("terrain", "string", "-", "flat or rough<k>"),
]

#: paper metric name -> (column, unit, description); Tables 7–8 and Figure 3 (j)–(l)
GAIT_METRIC_COLUMNS: list[tuple[str, str, str]] = [
    ("V_y", "m/s", "mean forward speed"),
    ("abs_V_x", "m/s", "mean |lateral speed|"),
    ("dz", "m", "mean torso height minus its initial height"),
    ("abs_X", "m", "mean |lateral position|"),
    ("abs_P", "W", "mean sum_j |tau_j * qd_j|"),
    ("abs_P_per_V_y", "J/m", "|P| / V_y"),
    ("abs_tau", "N*m", "mean sum_j |tau_j|"),
    ("abs_tau_per_V_y", "N*m*s/m", "|tau| / V_y"),
    ("W_step", "J/step", "mean integral |P| dt between consecutive heel strikes (either foot)"),
    ("W_dist", "J/m", "integral |P| dt / delta y"),
    ("CoT", "-", "integral |P| dt / (m g delta y)"),
    ("step_count", "steps", "heel strikes of either foot in the window"),
    ("cadence", "steps/min", "steps per minute between the first and last heel strike"),
    ("stride_length", "m", "mean forward torso travel between right heel strikes"),
    ("free_moment_peak", "N*m", "max |vertical free moment|"),
    ("free_moment_rms", "N*m", "RMS vertical free moment"),
    ("angmom_z_range", "kg*m^2/s", "max - min of vertical angular momentum"),
    ("episode_return", "-", "sum of step rewards over the whole rollout"),
    ("duration_s", "s", "rollout length"),
    ("window_s", "s", "steady-state window length (0 when the rollout ended before it)"),
]
GAIT_METRICS = Schema(
    "gait_metrics",
    tuple(_ROLLOUT_KEYS + [Column("terrain_seed", "int64", "-", "terrain seed (-1 on flat)")]
          + _floats(GAIT_METRIC_COLUMNS) + [Column("fell", "bool", "-", "the rollout ended by a fall")]),
)
CYCLE_QUANTITIES: tuple[str, ...] = ("V_y", "abs_V_x", "dz", "abs_X", "abs_P", "abs_tau")
GAIT_CYCLE = Schema(
    "gait_cycle",
    tuple(_ROLLOUT_KEYS + [
        Column("cycle_pct", "float64", "%", "percent of the right-foot stride (0 = heel strike)"),
        Column("n_strides", "int64", "-", "strides averaged"),
    ] + _floats([(q, u, d) for q, u, d in GAIT_METRIC_COLUMNS if q in CYCLE_QUANTITIES])),
)
PHASE_PORTRAITS = Schema(
    "phase_portraits",
    tuple(_ROLLOUT_KEYS + [
        Column("joint", "string", "-", "joint name"),
        Column("stride", "int64", "-", "stride index within the rollout"),
        Column("cycle_pct", "float64", "%", "percent of the right-foot stride"),
        Column("angle_rad", "float64", "rad", "joint angle"),
        Column("velocity_radps", "float64", "rad/s", "joint angular velocity"),
    ]),
)
#: per rollout: how the shoulders move and whether they follow the mode's arm–leg phase (issue 25)
ARM_SWING = Schema(
    "arm_swing",
    tuple(_ROLLOUT_KEYS + [
        Column("arm_phase", "string", "-", "the phase the mode asks for (armswing.modes.ARM_PHASES)"),
        Column("shoulder_rom_right_rad", "float64", "rad", "right shoulder range of motion (max - min) in the window"),
        Column("shoulder_rom_left_rad", "float64", "rad", "left shoulder range of motion in the window"),
        Column("arm_phase_corr_right", "float64", "-",
               "corr of the right shoulder with its hip in the mode's phase (modes.arm_leg_phase_correlation)"),
        Column("arm_phase_corr_left", "float64", "-", "the same for the left shoulder"),
        Column("window_s", "float64", "s", "steady-state window length"),
    ]),
)
#: per mode and reward term: the unweighted term's range over the steady-state windows of the flat
#: evaluations, pooled over seeds (Table 1's "value ranges ... before multiplication by their gains")
REWARD_RANGES = Schema(
    "reward_ranges",
    (
        Column("mode", "string", "-", "arm mode"),
        Column("term", "string", "-", "reward term (schema.REWARD_TERMS)"),
        Column("weight", "float64", "-", "its Table 2 weight in the evaluation's env config"),
        Column("p01", "float64", "term", "1st percentile of the unweighted term per control step"),
        Column("p99", "float64", "term", "99th percentile"),
        Column("min", "float64", "term", "smallest value"),
        Column("max", "float64", "term", "largest value"),
        Column("n_steps", "int64", "steps", "control steps pooled"),
        Column("n_rollouts", "int64", "-", "rollouts pooled"),
    ),
)
#: Table 2's weight key (config ``env``) of each reward term
REWARD_WEIGHT_KEYS: dict[str, str] = {
    "reward_duration": "duration_reward_weight", "reward_forward": "forward_reward_weight",
    "reward_lateral": "lateral_penalty_weight", "reward_vertical": "vertical_penalty_weight",
    "reward_power": "power_penalty_weight", "reward_arm_antiphase": "arm_antiphase_weight",
    "reward_arm_symmetry": "arm_symmetry_weight",
}

#: the trainer's learning_curve.parquet columns (DEVELOPING.md / issue 5)
CURVE_COLUMNS: list[tuple[str, str, str, str]] = [
    ("generation", "int64", "-", "ES generation"),
    ("env_steps", "int64", "steps", "environment steps so far"),
    ("wall_s", "float64", "s", "wall time so far"),
    ("pop_return_mean", "float64", "-", "mean episode return of the population"),
    ("pop_return_max", "float64", "-", "best episode return of the population"),
    ("elite_return_mean", "float64", "-", "mean episode return of the elites"),
    ("sac_return", "float64", "-", "episode return of the SAC actor"),
    ("q0", "float64", "-", "critic estimate Q(s0, pi(s0))"),
    ("alpha", "float64", "-", "SAC temperature"),
    ("critic_loss", "float64", "-", "critic loss"),
    ("actor_loss", "float64", "-", "actor loss"),
    ("sigma", "float64", "-", "ES standard deviation"),
    ("mean_episode_steps", "float64", "steps", "mean episode length of the population"),
    ("probe_vy_mps", "float64", "m/s", "walk probe: forward speed of the generation's best member (NaN = no probe)"),
    ("probe_distance_m", "float64", "m", "walk probe: distance covered in the flat rollout"),
    ("probe_walks", "float64", "-", "walk probe: 1 if it met walk-check's flat criterion, 0 if not, NaN = no probe"),
    ("sac_injected", "float64", "-", "update_scheme injection: 1 if the SAC actor replaced θ_c this generation, else 0; NaN otherwise"),
    ("pop_fitness_mean", "float64", "-", "mean ES fitness of the population: the return less train.phase_penalty (D-walk-33); "
     "the return itself in runs without it"),
]
#: curve columns a run trained before them lacks, and the column they equal there (filled on reading)
CURVE_COLUMNS_ADDED = {"pop_fitness_mean": "pop_return_mean"}
LEARNING_CURVE = Schema("learning_curve", tuple(Column(*c) for c in CURVE_COLUMNS))
LEARNING_CURVES = Schema(
    "learning_curves",
    tuple([Column("mode", "string", "-", "arm mode"), Column("seed", "int64", "-", "training seed")]
          + list(LEARNING_CURVE.columns)),
)


def _dtype_ok(series: pd.Series, dtype: str) -> bool:
    kind = series.dtype.kind
    if dtype == "string":
        return kind in "OUSTt" or isinstance(series.dtype, pd.StringDtype)
    if dtype == "float64":
        return kind in "fiu"
    if dtype == "int64":
        return kind in "iu"
    return kind == "b"


def validate_frame(df: pd.DataFrame, schema: Schema, *, allow_extra: bool = True) -> pd.DataFrame:
    """Check that ``df`` has every column of ``schema`` with a compatible dtype; return it cast.

    Integers are accepted for float columns (cast to float64). Raises ValueError naming the columns.
    """
    missing = [c.name for c in schema.columns if c.name not in df.columns]
    if missing:
        raise ValueError(f"{schema.name}: missing columns {missing}")
    bad = [f"{c.name} ({df[c.name].dtype}, expected {c.dtype})" for c in schema.columns
           if not _dtype_ok(df[c.name], c.dtype)]
    if bad:
        raise ValueError(f"{schema.name}: wrong dtypes: {', '.join(bad)}")
    extra = [c for c in df.columns if c not in schema.names]
    if extra and not allow_extra:
        raise ValueError(f"{schema.name}: undeclared columns {extra}")
    out = df.copy()
    for c in schema.columns:
        if c.dtype == "float64":
            out[c.name] = out[c.name].astype(np.float64)
        elif c.dtype == "string":
            out[c.name] = out[c.name].astype(object)
    return out


def write_parquet(df: pd.DataFrame, path: str | Path, schema: Schema,
                  metadata: dict[str, Any] | None = None) -> Path:
    """Validate and write ``df`` atomically (temporary name, then rename); metadata goes in as JSON."""
    df = validate_frame(df, schema)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    table = pa.Table.from_pandas(df.reset_index(drop=True), preserve_index=False)
    meta = dict(table.schema.metadata or {})
    units = {c.name: c.unit for c in schema.columns}
    meta[METADATA_KEY] = json.dumps({"schema": schema.name, "units": units, **(metadata or {})}).encode()
    table = table.replace_schema_metadata(meta)
    return atomic_write(path, lambda tmp: pq.write_table(table, tmp))


def read_metadata(path: str | Path) -> dict[str, Any]:
    """The ``armswing`` JSON metadata of a Parquet file ({} when absent)."""
    raw = pq.read_schema(path).metadata or {}
    return json.loads(raw[METADATA_KEY]) if METADATA_KEY in raw else {}


def read_parquet(path: str | Path, schema: Schema | None = None) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Read a Parquet file and its metadata; validate against ``schema`` (for eval files, derived
    from the ``mode`` in the metadata when ``schema`` is None)."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"path {str(path)!r} does not exist")
    df = pd.read_parquet(path)
    meta = read_metadata(path)
    if schema is None:
        if "mode" not in meta:
            raise ValueError(f"{path}: no schema given and no 'mode' in the armswing metadata")
        schema = eval_schema(meta["mode"])
    return validate_frame(df, schema), meta

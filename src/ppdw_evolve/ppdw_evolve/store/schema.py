"""The results database's tables (schema version :data:`SCHEMA_VERSION`; store/results.py
describes them) and the SQL that migrates an older schema."""

SCHEMA_VERSION = 2
RESULT_COLUMNS = (
    "fitness",
    "distance_m",
    "energy_paper_j",
    "efficiency_paper_j_per_m",
    "mechanical_energy_j",
    "cost_of_transport",
    "walking_cycle_s",
    "angular_velocity_rad_s",
    "terminated",
    "sim_time_s",
)
"""Result keys that also get their own column in ``individual`` (all keys are in ``result`` JSON)."""
VOLATILE_COLUMNS = {"run": ("started_at",), "generation": ("wall_time_s", "committed_at")}
"""Columns that legitimately differ between an uninterrupted and a resumed run."""

SCHEMA_SQL = f"""
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE run (
    id INTEGER PRIMARY KEY CHECK (id = 1), config_name TEXT NOT NULL, body TEXT, config_source TEXT,
    config_json TEXT NOT NULL, code_version TEXT NOT NULL, started_at TEXT NOT NULL);
CREATE TABLE session (
    id INTEGER PRIMARY KEY AUTOINCREMENT, mode TEXT NOT NULL, code_version TEXT NOT NULL,
    started_at TEXT NOT NULL);
CREATE TABLE generation (
    seed INTEGER NOT NULL, generation INTEGER NOT NULL, best_fitness REAL NOT NULL,
    mean_fitness REAL NOT NULL, worst_fitness REAL NOT NULL, evals INTEGER NOT NULL,
    wall_time_s REAL, committed_at TEXT NOT NULL, PRIMARY KEY (seed, generation));
CREATE TABLE individual (
    seed INTEGER NOT NULL, generation INTEGER NOT NULL, idx INTEGER NOT NULL, parent INTEGER,
    copied INTEGER, loci TEXT NOT NULL, {", ".join(c + (" TEXT" if c == "terminated" else " REAL") for c in RESULT_COLUMNS)},
    result TEXT NOT NULL, PRIMARY KEY (seed, generation, idx));
CREATE TABLE ga_state (
    seed INTEGER NOT NULL, generation INTEGER NOT NULL, state TEXT NOT NULL,
    PRIMARY KEY (seed, generation));
"""
TRIAL_TABLE_SQL = """
CREATE TABLE trial (
    id INTEGER PRIMARY KEY AUTOINCREMENT, seed INTEGER NOT NULL, generation INTEGER NOT NULL,
    idx INTEGER NOT NULL, distance_m REAL NOT NULL, seconds REAL NOT NULL, notes TEXT NOT NULL,
    recorded_at TEXT NOT NULL);
"""
SCHEMA_SQL += TRIAL_TABLE_SQL
MIGRATIONS = {1: TRIAL_TABLE_SQL}
"""SQL that takes a database from schema version N to N + 1."""

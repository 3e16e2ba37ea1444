-- dfsr results database (SQLite 3). One database holds any number of experiments (matrix
-- runs); every run row is one cell: one scenario, seed, variant combination and parameter
-- set, run by one process. Modelled on OMPL's benchmark database: experiments carry the
-- context, runs the configuration, and per-kind tables the measurements.
--
-- Writers insert one run and all of its child rows in one transaction, so a killed process
-- leaves either a whole cell or nothing. Readers (dfsr report, reports/plots/*.py) only read.
-- schema_version in `meta` changes whenever a column changes meaning; it is 2
-- (dfsr::reports::kSchemaVersion), written when the database is created. dfsr migrates a
-- version-1 database (the four seam columns of runs and the 'variant.<seam>' run parameters)
-- to run_variants in one transaction when it opens it for writing.
--
-- A cell's identity: runs.cell is the cell's canonical JSON (sorted keys) and cell_key its
-- 64-bit FNV-1a hash in 16 hex digits. Non-finite numbers are stored as NULL.
--
-- Seams (variants/seams.hpp) are rows, every seam alike: run_variants holds a run's canonical
-- spec per seam, `seams` the seam table of the dfsr that wrote the database, and the view
-- runs_with_variants (generated from `seams` by dfsr, not in this file) the runs with one
-- column per seam named by its matrix key: seed_generator, redundancy, stabbing, ...
-- `dfsr report --where` selects from that view, so "stabbing = 'brute'" filters by a seam.

CREATE TABLE IF NOT EXISTS meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
);

CREATE TABLE IF NOT EXISTS experiments (
  id          INTEGER PRIMARY KEY,
  name        TEXT NOT NULL,     -- matrix name (its file's "name"), or "paper" / "run"
  matrix      TEXT NOT NULL,     -- the matrix as canonical JSON (empty object for single runs)
  commit_id   TEXT NOT NULL,     -- git describe of the source tree
  compiler    TEXT NOT NULL,
  flags       TEXT NOT NULL,
  cpu         TEXT NOT NULL,
  host        TEXT NOT NULL,
  threads     INTEGER NOT NULL,
  date        TEXT NOT NULL,     -- ISO 8601 UTC, when the experiment row was created
  UNIQUE (name, matrix, commit_id, host)
);

CREATE TABLE IF NOT EXISTS runs (
  id            INTEGER PRIMARY KEY,
  experiment_id INTEGER NOT NULL REFERENCES experiments(id),
  cell_key      TEXT NOT NULL UNIQUE, -- hash of the cell's canonical JSON: the idempotence key
  cell_index    INTEGER NOT NULL,     -- index in its matrix (-1 for single runs)
  cell          TEXT NOT NULL,        -- the cell as canonical JSON
  scenario      TEXT NOT NULL,
  config        TEXT NOT NULL,        -- configuration name ("default", "paper", ...)
  seed          INTEGER NOT NULL,
  map_description TEXT NOT NULL,
  dynamic_obstacles INTEGER NOT NULL,
  ticks         INTEGER NOT NULL,
  wall_s        REAL,
  date          TEXT NOT NULL,        -- when the run finished
  threads       INTEGER,              -- worker threads of this run; NULL = experiments.threads
                                      -- (added with the writer: experiments.threads is the
                                      -- first run's, and a matrix may sweep threads)
  host_probe_version   INTEGER,       -- the host probe around the run's events (session 27,
  host_probe_before_ms REAL,          -- bench/host_probe.hpp): a fixed workload's time in ms,
  host_probe_after_ms  REAL           -- in the events' clock, just before and just after them;
                                      -- NULL if not measured. Versions do not compare.
);

-- The seams, in their canonical order (variants/seams.hpp): written by dfsr.
CREATE TABLE IF NOT EXISTS seams (
  name     TEXT PRIMARY KEY,      -- record name: run_variants.seam, results.jsonl "variants" key
  key      TEXT NOT NULL UNIQUE,  -- matrix key and runs_with_variants column ("seed_generator")
  title    TEXT NOT NULL,         -- human name ("seed generator")
  position INTEGER NOT NULL
);

-- A run's variants: one canonical spec per seam (RunRecord::variants).
CREATE TABLE IF NOT EXISTS run_variants (
  run_id INTEGER NOT NULL REFERENCES runs(id),
  seam   TEXT NOT NULL,   -- seams.name
  spec   TEXT NOT NULL,
  PRIMARY KEY (run_id, seam)
);

-- Swept and recorded parameters of a run (scale, obstacles, ticks, robot_radius, threads...).
CREATE TABLE IF NOT EXISTS run_parameters (
  run_id INTEGER NOT NULL REFERENCES runs(id),
  key    TEXT NOT NULL,
  value  TEXT NOT NULL,
  PRIMARY KEY (run_id, key)
);

-- Per-event-kind summary: decomposition, restoration, graph_update, tick.
CREATE TABLE IF NOT EXISTS events (
  run_id    INTEGER NOT NULL REFERENCES runs(id),
  kind      TEXT NOT NULL,
  count     INTEGER NOT NULL,
  total_s   REAL,
  mean_ms   REAL,
  median_ms REAL,
  p95_ms    REAL,
  max_ms    REAL,
  PRIMARY KEY (run_id, kind)
);

-- Every event's duration, for distributions (box plots).
CREATE TABLE IF NOT EXISTS event_samples (
  run_id INTEGER NOT NULL REFERENCES runs(id),
  kind   TEXT NOT NULL,
  idx    INTEGER NOT NULL,
  ms     REAL,
  PRIMARY KEY (run_id, kind, idx)
);

CREATE TABLE IF NOT EXISTS roadmap (
  run_id        INTEGER PRIMARY KEY REFERENCES runs(id),
  polytopes     INTEGER NOT NULL,
  edges         INTEGER NOT NULL,
  coverage      REAL,
  build_s       REAL,
  samples       INTEGER NOT NULL,
  rejected      INTEGER NOT NULL,
  graph_build_s REAL
);

-- Polyhedronization coverage over time.
CREATE TABLE IF NOT EXISTS coverage_trace (
  run_id    INTEGER NOT NULL REFERENCES runs(id),
  idx       INTEGER NOT NULL,
  polytopes INTEGER NOT NULL,
  seconds   REAL,
  coverage  REAL,
  PRIMARY KEY (run_id, idx)
);

CREATE TABLE IF NOT EXISTS checks (
  run_id             INTEGER PRIMARY KEY REFERENCES runs(id),
  checked_events     INTEGER NOT NULL,
  safety_violations  INTEGER NOT NULL,
  graph_mismatches   INTEGER NOT NULL,
  restore_mismatches INTEGER NOT NULL,
  ok                 INTEGER NOT NULL    -- 1 when all three counts are zero
);

-- Work counters of the run's event loop (door pairs, door LPs, pieces kept and dropped, nodes
-- restored...): RunRecord::counters. Added with the writer.
CREATE TABLE IF NOT EXISTS counters (
  run_id INTEGER NOT NULL REFERENCES runs(id),
  name   TEXT NOT NULL,
  value  INTEGER NOT NULL,
  PRIMARY KEY (run_id, name)
);

CREATE INDEX IF NOT EXISTS runs_by_scenario ON runs (scenario, config);

-- Navigation (`dfsr navigate`): one cell per scenario, experiment and navigation variant
-- combination (search, linear_solver, prediction horizon, warm start), its build context in
-- `experiments` (name 'navigate'); one row per trial, one per replan. Created by any writer
-- that opens an older database (IF NOT EXISTS), so schema_version stays 2.
CREATE TABLE IF NOT EXISTS navigation_cells (
  id            INTEGER PRIMARY KEY,
  experiment_id INTEGER NOT NULL REFERENCES experiments(id),
  cell_key      TEXT NOT NULL UNIQUE,
  cell          TEXT NOT NULL,        -- canonical JSON: scenario, config, experiment, seed,
                                      -- scale, v_max, a_max, search, linear_solver,
                                      -- prediction, warm_start, trials
  scenario      TEXT NOT NULL,
  config        TEXT NOT NULL,
  experiment    TEXT NOT NULL,        -- 'blocked' or 'random'
  seed          INTEGER NOT NULL,
  search        TEXT NOT NULL,        -- canonical spec of the path search seam
  linear_solver TEXT NOT NULL,        -- canonical spec of the QP's linear solver seam
  prediction    REAL NOT NULL,        -- prediction horizon (s); 0 = off (the paper)
  warm_start    INTEGER NOT NULL,
  threads       INTEGER NOT NULL,
  date          TEXT NOT NULL
);

CREATE TABLE IF NOT EXISTS navigation_trials (
  cell_id             INTEGER NOT NULL REFERENCES navigation_cells(id),
  idx                 INTEGER NOT NULL,
  start               TEXT NOT NULL,  -- JSON [x, y, z] (m)
  goal                TEXT NOT NULL,
  reached             INTEGER NOT NULL,
  success             INTEGER NOT NULL,  -- reached with no collision
  collisions          INTEGER NOT NULL,
  static_collisions   INTEGER NOT NULL,
  obstacle_collisions INTEGER NOT NULL,
  time_s              REAL,
  flown_m             REAL,
  shortest_m          REAL,             -- voxel A*, obstacles frozen at start; NULL: none
  initial_corridor_m  REAL,
  replans             INTEGER NOT NULL,
  replan_failures     INTEGER NOT NULL,
  stops               INTEGER NOT NULL,
  fallbacks           INTEGER NOT NULL,
  failure             TEXT NOT NULL,
  PRIMARY KEY (cell_id, idx)
);

-- One row per collision episode of a trial, at its first sample, with the facts its cause is
-- classified from (bench/include/dfsr/bench/collision_cause.hpp). Older databases get the
-- table empty (IF NOT EXISTS).
CREATE TABLE IF NOT EXISTS navigation_collisions (
  cell_id               INTEGER NOT NULL REFERENCES navigation_cells(id),
  trial                 INTEGER NOT NULL,
  idx                   INTEGER NOT NULL,
  t                     REAL NOT NULL,
  cause                 TEXT NOT NULL,
  obstacle              INTEGER NOT NULL,  -- -1: the static map
  position              TEXT NOT NULL,     -- JSON [x, y, z] (m)
  velocity              TEXT NOT NULL,     -- JSON [x, y, z] (m/s)
  since_tick_s          REAL,
  since_replan_s        REAL,              -- NULL: no plan yet
  closing_speed         REAL,
  obstacle_normal_speed REAL,
  robot_normal_speed    REAL,
  in_roadmap_leaf       INTEGER NOT NULL,
  in_corridor           INTEGER NOT NULL,
  holding               INTEGER NOT NULL,
  covered_at_tick       INTEGER NOT NULL,
  -- s: certified unavoidable from this far back; 0: not certified; NULL: not computed (rows
  -- written before session 19; older tables get the column added when opened for writing)
  unavoidable_from_s    REAL,
  PRIMARY KEY (cell_id, trial, idx)
);

CREATE TABLE IF NOT EXISTS navigation_replans (
  cell_id       INTEGER NOT NULL REFERENCES navigation_cells(id),
  trial         INTEGER NOT NULL,
  idx           INTEGER NOT NULL,
  update_ms     REAL,
  search_ms     REAL,
  trajectory_ms REAL,
  qp_iterations INTEGER NOT NULL,
  qp_attempts   INTEGER NOT NULL,
  PRIMARY KEY (cell_id, trial, idx)
);

-- What a navigation trial keeps for its pictures (`dfsr navigate` keeps it for the blocked-path
-- trial and a few random ones; `dfsr report` draws them): one row per snapshot of a plan, and
-- one row per trial with its flown track and the map near flight height. The JSON formats are
-- docs/FORMATS.md's "pictures" key of navigation.jsonl. Created like the tables above.
CREATE TABLE IF NOT EXISTS navigation_snapshots (
  cell_id INTEGER NOT NULL REFERENCES navigation_cells(id),
  trial   INTEGER NOT NULL,
  idx     INTEGER NOT NULL,
  event   INTEGER NOT NULL,   -- a replan's before and after share it
  role    TEXT NOT NULL,      -- 'plan', 'before' or 'after'
  reason  TEXT NOT NULL,      -- why the event was kept ('first replan', ...)
  time_s  REAL NOT NULL,
  data    TEXT NOT NULL,      -- JSON: robot, corridor rows, trajectory, doors, obstacles
  PRIMARY KEY (cell_id, trial, idx)
);

CREATE TABLE IF NOT EXISTS navigation_tracks (
  cell_id INTEGER NOT NULL REFERENCES navigation_cells(id),
  trial   INTEGER NOT NULL,
  track   TEXT NOT NULL,      -- JSON [[x, y, z], ...] at 10 Hz
  map     TEXT NOT NULL,      -- JSON map slice: x0, y0, resolution, z_lo, z_hi, nx, ny, runs
  PRIMARY KEY (cell_id, trial)
);

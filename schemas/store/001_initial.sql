-- canyon store index, schema version 1.
-- The index is a GeoPackage 1.3 file (application_id 'GPKG'), so QGIS and GDAL open it and show
-- the `tiles` layer (the tile grid with footprints). canyon's own tables are registered in
-- gpkg_contents as attribute tables. The schema version lives in store_meta('schema_version'):
-- PRAGMA user_version is taken by GeoPackage. Applied in one transaction by StoreIndex::open.

PRAGMA application_id = 1196444487;
PRAGMA user_version = 10300;

CREATE TABLE gpkg_spatial_ref_sys (
  srs_name TEXT NOT NULL,
  srs_id INTEGER NOT NULL PRIMARY KEY,
  organization TEXT NOT NULL,
  organization_coordsys_id INTEGER NOT NULL,
  definition TEXT NOT NULL,
  description TEXT
);
CREATE TABLE gpkg_contents (
  table_name TEXT NOT NULL PRIMARY KEY,
  data_type TEXT NOT NULL,
  identifier TEXT UNIQUE,
  description TEXT DEFAULT '',
  last_change DATETIME NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')),
  min_x DOUBLE, min_y DOUBLE, max_x DOUBLE, max_y DOUBLE,
  srs_id INTEGER,
  CONSTRAINT fk_gc_r_srs_id FOREIGN KEY (srs_id) REFERENCES gpkg_spatial_ref_sys(srs_id)
);
CREATE TABLE gpkg_geometry_columns (
  table_name TEXT NOT NULL,
  column_name TEXT NOT NULL,
  geometry_type_name TEXT NOT NULL,
  srs_id INTEGER NOT NULL,
  z TINYINT NOT NULL,
  m TINYINT NOT NULL,
  CONSTRAINT pk_geom_cols PRIMARY KEY (table_name, column_name),
  CONSTRAINT fk_gc_tn FOREIGN KEY (table_name) REFERENCES gpkg_contents(table_name),
  CONSTRAINT fk_gc_srs FOREIGN KEY (srs_id) REFERENCES gpkg_spatial_ref_sys(srs_id)
);
INSERT INTO gpkg_spatial_ref_sys VALUES
  ('Undefined cartesian SRS', -1, 'NONE', -1, 'undefined', 'undefined cartesian coordinate reference system'),
  ('Undefined geographic SRS', 0, 'NONE', 0, 'undefined', 'undefined geographic coordinate reference system');

-- Key/value facts about the store: schema_version, the grid definition (crs_wkt, origin_x,
-- origin_y, resolution_m, tile_size_cells, cells_x, cells_y, grid_key), created_at.
CREATE TABLE store_meta (
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL
);

-- One row per `canyon map` invocation (or shard of one).
CREATE TABLE runs (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  job_name TEXT NOT NULL,
  job_path TEXT NOT NULL,
  job_hash TEXT NOT NULL,            -- SHA-256 of the job file's bytes
  inputs_json TEXT NOT NULL,         -- [{"path":..,"sha256":..,"bytes":..}, ...]
  shard TEXT NOT NULL DEFAULT '',    -- "K/N" or ''
  host TEXT NOT NULL DEFAULT '',
  started_at TEXT NOT NULL,          -- UTC ISO 8601
  finished_at TEXT,
  status TEXT NOT NULL,              -- running | done | failed | interrupted
  units_total INTEGER NOT NULL DEFAULT 0,
  units_computed INTEGER NOT NULL DEFAULT 0,
  units_reused INTEGER NOT NULL DEFAULT 0,
  units_failed INTEGER NOT NULL DEFAULT 0,
  message TEXT NOT NULL DEFAULT ''
);

-- Time slots. A slot is published (readers may use it) when every expected unit of it has a
-- unit row with the expected fingerprint; published_version is the digest of those fingerprints.
CREATE TABLE slots (
  id TEXT PRIMARY KEY,               -- e.g. 20260427T1400Z (UTC start)
  start_utc TEXT NOT NULL,
  end_utc TEXT NOT NULL,
  epochs INTEGER NOT NULL,
  published_at TEXT,
  published_run INTEGER,
  published_version TEXT
);

CREATE TABLE heights (
  idx INTEGER PRIMARY KEY,
  height_m REAL NOT NULL,            -- above ground
  label TEXT NOT NULL UNIQUE         -- directory name, e.g. h010m
);

-- The tile grid (GeoPackage feature table).
CREATE TABLE tiles (
  fid INTEGER PRIMARY KEY AUTOINCREMENT,
  geom POLYGON,
  tx INTEGER NOT NULL,
  ty INTEGER NOT NULL,
  x_min REAL NOT NULL, y_min REAL NOT NULL, x_max REAL NOT NULL, y_max REAL NOT NULL,
  nx INTEGER NOT NULL,
  ny INTEGER NOT NULL,
  UNIQUE (tx, ty)
);

-- What the latest run of the job expects each unit to be (its input fingerprint).
CREATE TABLE expected_units (
  slot_id TEXT NOT NULL REFERENCES slots(id),
  height_idx INTEGER NOT NULL REFERENCES heights(idx),
  tx INTEGER NOT NULL,
  ty INTEGER NOT NULL,
  fingerprint TEXT NOT NULL,
  run_id INTEGER NOT NULL,
  PRIMARY KEY (slot_id, height_idx, tx, ty)
);

-- Completed units. Written in one transaction after the unit's rasters are renamed into place.
CREATE TABLE units (
  slot_id TEXT NOT NULL,
  height_idx INTEGER NOT NULL,
  tx INTEGER NOT NULL,
  ty INTEGER NOT NULL,
  fingerprint TEXT NOT NULL,         -- digest of every input the unit depends on
  run_id INTEGER NOT NULL,
  created_at TEXT NOT NULL,
  compute_s REAL NOT NULL,
  cells INTEGER NOT NULL,
  obstacle_cells INTEGER NOT NULL,
  nofix_cells INTEGER NOT NULL,      -- no fix at any epoch of the slot
  PRIMARY KEY (slot_id, height_idx, tx, ty)
);

-- One row per variable of a unit: the file (relative to the store), its band, checksum, stats.
CREATE TABLE rasters (
  slot_id TEXT NOT NULL,
  height_idx INTEGER NOT NULL,
  tx INTEGER NOT NULL,
  ty INTEGER NOT NULL,
  variable TEXT NOT NULL,            -- error_max_m | error_mean_m | cp | n_sats_used | hdop | mask
  path TEXT NOT NULL,
  band INTEGER NOT NULL,
  sha256 TEXT NOT NULL,              -- of the whole file
  min REAL, mean REAL, max REAL,     -- over valid cells; NULL when none
  valid_cells INTEGER NOT NULL,
  created_at TEXT NOT NULL,
  PRIMARY KEY (slot_id, height_idx, tx, ty, variable)
);
CREATE INDEX rasters_path ON rasters(path);

-- VRT mosaics of published slots, one per (slot, height, variable).
CREATE TABLE mosaics (
  slot_id TEXT NOT NULL,
  height_idx INTEGER NOT NULL,
  variable TEXT NOT NULL,
  path TEXT NOT NULL,
  PRIMARY KEY (slot_id, height_idx, variable)
);

INSERT INTO gpkg_contents (table_name, data_type, identifier, description) VALUES
  ('runs', 'attributes', 'runs', 'canyon map runs'),
  ('slots', 'attributes', 'slots', 'time slots and their publication'),
  ('units', 'attributes', 'units', 'completed work units'),
  ('rasters', 'attributes', 'rasters', 'raster files of the units');

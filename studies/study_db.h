/* sprung — studies/study_db.h: the studies' runs through the sweep engine (cli/sweep.h).
 *
 * A study declares its runs as the points of an in-process sweep; each point's JSON (the
 * library's drop or walk JSON, and for the runs a figure draws the decimated time series) is
 * committed to DIR/runs.db as it finishes, and the study's tables and figures are built from
 * what is read back from there. A rerun finds the points already recorded and runs only the
 * rest (--fresh starts over); the points spread over --jobs threads. */
#ifndef SPRUNG_STUDY_DB_H
#define SPRUNG_STUDY_DB_H

#include <cjson/cJSON.h>

#include "record.h"
#include "sprung/robots/report.h"
#include "sweep.h"
#include "walk_record.h"

/// A point's result: doc printed by the one JSON writer (json_out.h) into r (ok), or, out of
/// memory, the reason in r->error. Takes doc (deleted here; NULL counts as out of memory).
void study_result(SweepResult* r, cJSON* doc);

/// The library's JSON of a walk or a drop (spr_walk_json, spr_drop_json) as a node holding that
/// text as it is; NULL when out of memory.
cJSON* study_walk_node(const sprStandardManParams* p, const sprWalkResult* w);
cJSON* study_drop_node(const sprBioBipedParams* p, const sprDropResult* d);

/// The results back from that JSON: every number the JSON holds, bit for bit. The fields the
/// JSON of a drive mode omits (drift in motion input, tracking in torque input) get the values
/// spr_standard_man_walk gives them there; max_gearbox is the largest of peak_gearbox.
void walk_result_from_json(const cJSON* o, sprWalkResult* w);
void drop_result_from_json(const cJSON* o, sprDropResult* d);

/// A record's columns as one JSON object of arrays, and back (0, or -1 if a column is missing
/// or out of memory). The record read back owns its columns (free with *_record_free).
cJSON* walk_record_tree(const WalkRecord* r);
int walk_record_from_json(const cJSON* o, WalkRecord* r);
cJSON* drop_record_tree(const DropRecord* r);
int drop_record_from_json(const cJSON* o, DropRecord* r);

/// Open the sweep's database (the study's DIR/runs.db; --fresh: delete it first), forget
/// failed points (they run again), run the missing ones on jobs threads, and leave the
/// database open for reading back (*db). x says how many ran now and how many were found
/// recorded. 0, or -1 with the error printed.
int study_db_run(Sweep* sw, int fresh, int jobs, SweepRunner fn, void* user, SweepDb** db, SweepExec* x);
/// Read point i back and parse it: its JSON object (free with cJSON_Delete), or NULL with the
/// error (the point's own failure, or why it could not be read) in err.
cJSON* study_db_point(SweepDb* db, const Sweep* sw, int i, char* err, size_t errsz);

/// Write a study's document and a line end into an output of cli_open_out and close it: 0, or
/// -1 with the error printed (the file at path is then left as it was).
int study_write_json(FILE* f, const char* path, const cJSON* doc);

/// A double as the shortest text that reads back as itself (a point's parameter value).
void study_num_text(double v, char* out, size_t n);

#endif

#!/usr/bin/env bash
# pg_railvibd.sh — bin/railvibd on a PostgreSQL store, for running the SQLite
# service tests (tests/service/run.sh) unchanged on PostgreSQL: RAILVIBD
# points here, and every --data DIR gets a database of its own on the server
# of RV_PG_SERVER (postgresql://USER@HOST:PORT), created on first use, so the
# daemons of a test share a store exactly when they share a --data folder.
# Then the real binary (RV_PG_REAL_RAILVIBD) is exec'ed with --store added:
# the process id is the daemon's, as the tests expect.
set -u
data=var
prev=""
for a in "$@"; do
    case "$a" in --data=*) data=${a#--data=} ;; esac
    [ "$prev" = --data ] && data=$a
    prev=$a
done
[ -n "${RAILVIBD_DATA:-}" ] && [ "$data" = var ] && data=$RAILVIBD_DATA
db=rv_$(printf '%s' "$(realpath -m "$data")" | sha1sum | cut -c1-16)
: "${RV_PG_PSQL:=psql}"
if ! "$RV_PG_PSQL" -X -q -A -t -d "$RV_PG_SERVER/postgres" \
    -c "select 1 from pg_database where datname = '$db'" 2>/dev/null | grep -q 1; then
    # two daemons starting on one folder at once: one creates, the other's error is harmless
    "$RV_PG_PSQL" -X -q -d "$RV_PG_SERVER/postgres" -c "create database $db" >/dev/null 2>&1
fi
exec "$RV_PG_REAL_RAILVIBD" --store "$RV_PG_SERVER/$db" "$@"

# pg.sh — a throwaway PostgreSQL server for the tests and benchmarks of the
# PostgreSQL job store (sourced after lib.sh or on its own): Debian's
# postgresql package, initdb in a temporary folder, listening on a free
# loopback port only, run as an unprivileged user (CI runs as root and
# PostgreSQL refuses to run as root: then the system user "nobody" runs it
# in a folder it owns). Trust authentication, on 127.0.0.1 only; fsync off
# unless PG_FSYNC=on (a test database: a crash of the machine may lose it).
#
#   pg_start      sets PG_URL (postgresql://railvib@127.0.0.1:PORT/railvib),
#                 PG_DIR, PG_PID; returns 1 (with the reason) when it cannot
#   pg_stop       stops it and removes its folder
#   pg_sql SQL    one statement through psql, the answer unaligned

pg_bin() {
    local d
    d=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)
    [ -n "$d" ] && [ -x "$d/initdb" ] && echo "$d"
}

pg_as() { # COMMAND... — as the server's user
    if [ "$(id -u)" = 0 ]; then runuser -u nobody -- "$@"; else "$@"; fi
}

pg_start() {
    PG_BIN=$(pg_bin) || { echo "pg.sh: no PostgreSQL server (Debian package postgresql)"; return 1; }
    PG_DIR=$(mktemp -d /tmp/railvib-pg.XXXXXX)
    chmod 700 "$PG_DIR"
    [ "$(id -u)" = 0 ] && chown nobody:nogroup "$PG_DIR"
    if ! pg_as "$PG_BIN/initdb" -D "$PG_DIR/data" -U railvib -A trust -E UTF8 --no-sync \
        >"$PG_DIR/initdb.log" 2>&1; then
        echo "pg.sh: initdb failed:"; cat "$PG_DIR/initdb.log"; return 1
    fi
    PG_PORT=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
    pg_as "$PG_BIN/postgres" -D "$PG_DIR/data" -p "$PG_PORT" -k "$PG_DIR" \
        -c listen_addresses=127.0.0.1 -c fsync="${PG_FSYNC:-off}" \
        -c synchronous_commit="${PG_FSYNC:-off}" -c full_page_writes="${PG_FSYNC:-off}" \
        -c max_connections=200 -c shared_buffers=64MB >"$PG_DIR/server.log" 2>&1 &
    local i
    for i in $(seq 100); do
        "$PG_BIN/pg_isready" -q -h 127.0.0.1 -p "$PG_PORT" && break
        sleep 0.1
    done
    # the postmaster itself (not the runuser or subshell in between)
    PG_PID=$(head -n 1 "$PG_DIR/data/postmaster.pid" 2>/dev/null)
    if ! "$PG_BIN/pg_isready" -q -h 127.0.0.1 -p "$PG_PORT"; then
        echo "pg.sh: the server did not start:"; cat "$PG_DIR/server.log"; return 1
    fi
    "$PG_BIN/createdb" -h 127.0.0.1 -p "$PG_PORT" -U railvib railvib || return 1
    PG_URL="postgresql://railvib@127.0.0.1:$PG_PORT/railvib"
}

pg_sql() {
    PGOPTIONS='-c client_min_messages=warning' "$PG_BIN/psql" -X -q -A -t -h 127.0.0.1 -p "$PG_PORT" -U railvib -d railvib -c "$1"
}

pg_stop() {
    # a fast shutdown (SIGINT), waited for up to 10 s
    if [ -n "${PG_PID:-}" ] && kill -INT "$PG_PID" 2>/dev/null; then
        local i
        for i in $(seq 100); do
            kill -0 "$PG_PID" 2>/dev/null || break
            sleep 0.1
        done
    fi
    PG_PID=""
    [ -n "${PG_DIR:-}" ] && rm -rf "$PG_DIR"
    PG_DIR=""
}

// check.mjs — JSON Schema checks of railvib's documents, for tests/api/run.sh.
//
// Every schema in schemas/ is loaded into one Ajv (JSON Schema 2020-12, with
// formats), keyed by its $id (https://railvib.dev/schemas/NAME), so the
// schemas' relative $refs resolve among themselves exactly as they do for any
// other 2020-12 validator. openapi.yaml's own schemas (components.schemas and
// the inline schemas of its operations) are added too, their $refs rewritten
// from file paths ("./schemas/x.json", "#/components/schemas/Y") to those ids.
//
// Each check prints "ok   api/LABEL" or "FAIL api/LABEL: reason" (the errors,
// abridged); tests/api/run.sh counts the lines. The exit status is 1 when a
// check failed, 2 for a usage or setup error.
//
//   node check.mjs schemas                    compile every schemas/*.json (strict mode)
//   node check.mjs valid NAME FILE...         each FILE must be valid against schemas/NAME
//   node check.mjs by-kind SUFFIX FILE...     each FILE against schemas/<its kind>SUFFIX
//   node check.mjs invalid NAME FILE...       each FILE must be invalid against schemas/NAME
//   node check.mjs openapi FILE [EXAMPLES]    every example in the OpenAPI document
//                                             against its schema; an example named
//                                             like a file EXAMPLES/NAME.json must
//                                             equal that file
//   node check.mjs requests FILE DIR          write the request examples of the
//                                             OpenAPI document to DIR/*.json
//   node check.mjs accepts BASE FILE...       POST each FILE to railvibd --role api:
//                                             the job code must accept it (202)
//   node check.mjs live BASE JOB RESULT BAD PROBLEM OPENAPI
//                                             the documents of a running railvibd
//                                             against their schemas (see cmdLive)
//
// The root of the checkout is the current directory (run.sh cds there).

import Ajv2020 from "ajv/dist/2020.js";
import addFormats from "ajv-formats";
import { readFileSync, readdirSync, existsSync, writeFileSync } from "node:fs";
import { basename, join } from "node:path";
import { isDeepStrictEqual } from "node:util";
import YAML from "yaml";

const SCHEMA_DIR = "schemas";
const ID_BASE = "https://railvib.dev/schemas/";
const OPENAPI_BASE = "https://railvib.dev/openapi.yaml/";

let failures = 0;

function ok(label) {
    console.log(`ok   api/${label}`);
}

function fail(label, why) {
    failures++;
    console.log(`FAIL api/${label}: ${why}`);
}

// A few of Ajv's errors, one line: "instancePath rule; ..." (oneOf failures
// list every branch, so only the first ones are shown).
function describe(errors) {
    if (!errors || errors.length === 0) return "no error reported";
    const shown = errors.slice(0, 6).map((e) => {
        const where = e.instancePath === "" ? "(root)" : e.instancePath;
        let extra = "";
        if (e.params && e.params.additionalProperty) extra = ` '${e.params.additionalProperty}'`;
        if (e.params && e.params.missingProperty) extra = ` '${e.params.missingProperty}'`;
        return `${where} ${e.message}${extra}`;
    });
    const more = errors.length > 6 ? `; ... ${errors.length - 6} more` : "";
    return shown.join("; ") + more;
}

function readJson(file) {
    return JSON.parse(readFileSync(file, "utf8"));
}

// strict: unknown keywords, misplaced ones and the like are errors in the
// project's own schemas. Two of Ajv's strict rules are off because the schemas
// use plain 2020-12 idioms they flag: "required" inside a oneOf/not branch
// naming properties declared beside it (ground.schema.json's material pairs),
// and "type" left to a $ref'd subschema.
function makeAjv() {
    const ajv = new Ajv2020({ strict: true, strictRequired: false, strictTypes: false, allErrors: true });
    addFormats(ajv);
    // OpenAPI 3.1's extra schema keywords (annotations only)
    for (const k of ["discriminator", "xml", "externalDocs", "example"]) ajv.addKeyword(k);
    return ajv;
}

// Loads schemas/*.json into ajv; returns [file, schema] pairs.
function loadSchemas(ajv) {
    const files = readdirSync(SCHEMA_DIR)
        .filter((f) => f.endsWith(".json"))
        .sort();
    const out = [];
    for (const f of files) {
        const schema = readJson(join(SCHEMA_DIR, f));
        if (schema.$id !== ID_BASE + f) {
            throw new Error(`${SCHEMA_DIR}/${f}: $id is ${schema.$id}, expected ${ID_BASE + f}`);
        }
        ajv.addSchema(schema);
        out.push([f, schema]);
    }
    return out;
}

function validator(ajv, name) {
    const v = ajv.getSchema(ID_BASE + name);
    if (!v) throw new Error(`no schema ${SCHEMA_DIR}/${name}`);
    return v;
}

function cmdSchemas() {
    const ajv = makeAjv();
    let pairs;
    try {
        pairs = loadSchemas(ajv);
    } catch (e) {
        fail("schemas/load", e.message);
        return;
    }
    for (const [f] of pairs) {
        try {
            ajv.getSchema(ID_BASE + f);
            ok(`schema/${f}`);
        } catch (e) {
            fail(`schema/${f}`, e.message);
        }
    }
}

function parseFile(label, file) {
    try {
        return { doc: readJson(file) };
    } catch (e) {
        fail(label, `${file}: not JSON (${e.message})`);
        return null;
    }
}

function cmdValid(name, files, want) {
    const ajv = makeAjv();
    loadSchemas(ajv);
    const v = validator(ajv, name);
    for (const file of files) {
        const label = `${want ? "valid" : "invalid"}/${basename(name, ".schema.json")}/${basename(file)}`;
        const p = parseFile(label, file);
        if (!p) continue;
        const good = v(p.doc);
        if (good === want) ok(label);
        else if (want) fail(label, describe(v.errors));
        else fail(label, "the schema accepts it, the code refuses it");
    }
}

function cmdByKind(suffix, files) {
    const ajv = makeAjv();
    loadSchemas(ajv);
    for (const file of files) {
        const label = `result/${basename(file)}`;
        const p = parseFile(label, file);
        if (!p) continue;
        const kind = p.doc && typeof p.doc.kind === "string" ? p.doc.kind : null;
        if (!kind) {
            fail(label, "no string member kind");
            continue;
        }
        if (!existsSync(join(SCHEMA_DIR, kind + suffix))) {
            fail(label, `no schema ${SCHEMA_DIR}/${kind}${suffix}`);
            continue;
        }
        const v = validator(ajv, kind + suffix);
        if (v(p.doc)) ok(label);
        else fail(label, describe(v.errors));
    }
}

// ---- openapi.yaml ---------------------------------------------------------------

// A copy of an OpenAPI schema whose $refs name ajv ids instead of files.
function rewriteRefs(node) {
    if (Array.isArray(node)) return node.map(rewriteRefs);
    if (node === null || typeof node !== "object") return node;
    const out = {};
    for (const [k, v] of Object.entries(node)) {
        if (k === "$ref" && typeof v === "string") {
            const file = v.match(/^(?:\.\/)?schemas\/(.+)$/);
            const comp = v.match(/^#\/components\/schemas\/(.+)$/);
            if (file) out[k] = ID_BASE + file[1];
            else if (comp) out[k] = OPENAPI_BASE + "components/schemas/" + comp[1];
            else throw new Error(`unsupported $ref ${v}`);
        } else {
            out[k] = rewriteRefs(v);
        }
    }
    return out;
}

// Follows a local reference "#/components/..." of the OpenAPI document.
function deref(api, node) {
    let seen = 0;
    while (node && typeof node === "object" && typeof node.$ref === "string" && seen++ < 10) {
        const m = node.$ref.match(/^#\/(.+)$/);
        if (!m) return node;
        node = m[1].split("/").reduce((o, key) => (o ? o[key.replace(/~1/g, "/").replace(/~0/g, "~")] : o), api);
    }
    return node;
}

// Every (label, schema, examples) of the document: media types, parameters
// and headers, in operations and in components.
function collectExamples(api) {
    const found = [];
    const objectWithSchema = (label, obj) => {
        obj = deref(api, obj);
        if (!obj || typeof obj !== "object") return;
        if (obj.content) {
            for (const [mt, media] of Object.entries(obj.content)) mediaOrParam(`${label} ${mt}`, media);
        }
        if (obj.schema) mediaOrParam(label, obj);
        if (obj.headers) {
            for (const [h, header] of Object.entries(obj.headers)) objectWithSchema(`${label} header ${h}`, header);
        }
    };
    const mediaOrParam = (label, media) => {
        const examples = [];
        if ("example" in media) examples.push(["example", media.example]);
        for (const [name, ex] of Object.entries(media.examples || {})) {
            const e = deref(api, ex);
            if (e && "value" in e) examples.push([name, e.value]);
        }
        if (examples.length > 0) found.push({ label, schema: media.schema, examples });
    };
    for (const [path, item] of Object.entries(api.paths || {})) {
        for (const [method, op] of Object.entries(item)) {
            if (method === "parameters") {
                for (const p of op) objectWithSchema(`${path} parameter ${deref(api, p).name}`, p);
                continue;
            }
            if (!op || typeof op !== "object") continue;
            const where = `${method.toUpperCase()} ${path}`;
            for (const p of op.parameters || []) objectWithSchema(`${where} parameter ${deref(api, p).name}`, p);
            if (op.requestBody) objectWithSchema(`${where} request`, op.requestBody);
            for (const [code, resp] of Object.entries(op.responses || {})) {
                objectWithSchema(`${where} ${code}`, resp);
            }
        }
    }
    return found;
}

function cmdOpenapi(file, exampleDir) {
    let api;
    try {
        api = YAML.parse(readFileSync(file, "utf8"));
    } catch (e) {
        fail("openapi/parse", e.message);
        return;
    }
    const ajv = makeAjv();
    loadSchemas(ajv);
    for (const [name, schema] of Object.entries((api.components && api.components.schemas) || {})) {
        ajv.addSchema({ ...rewriteRefs(schema), $id: OPENAPI_BASE + "components/schemas/" + name });
    }
    const found = collectExamples(api);
    if (found.length === 0) fail("openapi/examples", "the document has no examples");
    let n = 0;
    for (const { label, schema, examples } of found) {
        for (const [name, value] of examples) {
            const l = `openapi/${label.replace(/\s+/g, " ")} [${name}]`;
            if (!schema) {
                fail(l, "an example without a schema");
                continue;
            }
            let v;
            try {
                v = ajv.compile({ ...rewriteRefs(schema), $id: `${OPENAPI_BASE}inline/${n++}` });
            } catch (e) {
                fail(l, `schema does not compile: ${e.message}`);
                continue;
            }
            if (!v(value)) {
                fail(l, describe(v.errors));
                continue;
            }
            // an example named after a file of examples/ is that file, verbatim
            const twin = exampleDir ? join(exampleDir, name + ".json") : null;
            if (twin && existsSync(twin) && !isDeepStrictEqual(value, readJson(twin))) {
                fail(l, `differs from ${twin}`);
                continue;
            }
            ok(l);
        }
    }
}

// Writes the request-body examples of the document's POST operations to
// DIR/NAME.json (for `accepts`: the job code must accept them too).
function cmdRequests(file, dir) {
    const api = YAML.parse(readFileSync(file, "utf8"));
    let n = 0;
    for (const [path, item] of Object.entries(api.paths || {})) {
        const body = item.post && deref(api, item.post.requestBody);
        const media = body && body.content && body.content["application/json"];
        for (const [name, ex] of Object.entries((media && media.examples) || {})) {
            const e = deref(api, ex);
            if (!e || !("value" in e)) continue;
            writeFileSync(join(dir, `${path.replace(/\W+/g, "_")}.${name}.json`), JSON.stringify(e.value));
            n++;
        }
    }
    if (n === 0) fail("openapi/requests", "no request examples");
}

// ---- a running railvibd -------------------------------------------------------------

// Numbers equal to a relative 1e-9 (a result read back through another JSON
// parser may differ in the last bit of a shortest round-trip print), the rest
// exactly. Returns "" or where they first differ.
function differs(a, b, where = "") {
    if (typeof a === "number" && typeof b === "number") {
        return Math.abs(a - b) <= 1e-9 * Math.max(Math.abs(a), Math.abs(b)) ? "" : `${where || "/"}: ${a} vs ${b}`;
    }
    if (Array.isArray(a) && Array.isArray(b)) {
        if (a.length !== b.length) return `${where || "/"}: ${a.length} vs ${b.length} items`;
        for (let i = 0; i < a.length; i++) {
            const d = differs(a[i], b[i], `${where}/${i}`);
            if (d) return d;
        }
        return "";
    }
    if (a && b && typeof a === "object" && typeof b === "object") {
        const ka = Object.keys(a).sort(), kb = Object.keys(b).sort();
        if (ka.join() !== kb.join()) return `${where || "/"}: members ${ka} vs ${kb}`;
        for (const k of ka) {
            const d = differs(a[k], b[k], `${where}/${k}`);
            if (d) return d;
        }
        return "";
    }
    return a === b ? "" : `${where || "/"}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`;
}

async function request(base, method, path, { body, headers = {} } = {}) {
    const res = await fetch(base + path, { method, body, headers, signal: AbortSignal.timeout(30000) });
    const text = await res.text();
    let doc = null;
    try {
        doc = JSON.parse(text);
    } catch {
        doc = null;
    }
    return { status: res.status, type: res.headers.get("content-type") || "", headers: res.headers, text, doc };
}

// One live check: the status and media type wanted, the document valid
// against schemas/NAME; extra(res) may return a further complaint.
function expect(ajv, label, res, status, type, name, extra) {
    const why = [];
    if (res.status !== status) why.push(`HTTP ${res.status}, expected ${status}`);
    if (!res.type.startsWith(type)) why.push(`Content-Type ${res.type}, expected ${type}`);
    if (name) {
        const v = validator(ajv, name);
        if (res.doc === null) why.push(`not JSON: ${res.text.slice(0, 120)}`);
        else if (!v(res.doc)) why.push(`not a valid ${name}: ${describe(v.errors)}`);
    }
    if (why.length === 0 && extra) {
        const more = extra(res);
        if (more) why.push(more);
    }
    if (why.length) fail(label, why.join("; "));
    else ok(label);
}

// POST /v1/jobs of each file to a daemon that only validates (--role api):
// accepted (202, or 201 when an identical document is stored) means the job
// code (rvs_run_job with validate_only) found the document valid.
async function cmdAccepts(base, files) {
    for (const file of files) {
        const label = `code-valid/${basename(file)}`;
        const res = await request(base, "POST", "/v1/jobs", {
            body: readFileSync(file),
            headers: { "Content-Type": "application/json" },
        });
        if (res.status === 202 || res.status === 201) ok(label);
        else fail(label, `HTTP ${res.status}: ${res.text.slice(0, 300)}`);
    }
}

// The service's own documents against their schemas, on a daemon with a
// worker: health, presets, a small job submitted, polled, fetched (and the
// same from the store), the list, /v1/run, and the problems of the usual
// mistakes. cliResult and cliProblem are what `railvib run` wrote for the
// same small job and bad job: the service must answer the same documents.
async function cmdLive(base, smallJob, cliResult, badJob, cliProblem, openapiFile) {
    const ajv = makeAjv();
    loadSchemas(ajv);
    const json = { "Content-Type": "application/json" };
    const small = readFileSync(smallJob, "utf8");

    expect(ajv, "live/healthz", await request(base, "GET", "/healthz"), 200, "application/json", "health.schema.json",
        (r) => (r.doc.status === "ok" ? "" : `status ${r.doc.status}`));
    expect(ajv, "live/openapi.yaml", await request(base, "GET", "/openapi.yaml"), 200, "application/yaml", null,
        (r) => (r.text === readFileSync(openapiFile, "utf8") ? "" : "differs from openapi.yaml"));
    expect(ajv, "live/presets", await request(base, "GET", "/v1/presets"), 200, "application/json", "presets.schema.json",
        (r) => {
            const want = readdirSync("examples").filter((f) => f.endsWith(".json")).map((f) => f.slice(0, -5)).sort();
            const got = Object.keys(r.doc.examples).sort();
            if (want.join() !== got.join()) return `examples ${got} vs examples/ ${want}`;
            for (const g of Object.keys(r.doc.grounds)) {
                if (differs(r.doc.grounds[g], readJson(`examples/grounds/${g}.json`))) return `ground ${g} differs from its file`;
            }
            return "";
        });

    const first = await request(base, "POST", "/v1/jobs", { body: small, headers: json });
    expect(ajv, "live/submit", first, 202, "application/json", "job_status.schema.json", (r) =>
        r.headers.get("location") === `/v1/jobs/${r.doc.id}` ? "" : `Location ${r.headers.get("location")}`);
    if (first.status !== 202 || !first.doc) return;
    const id = first.doc.id;

    // poll: every status document on the way must be valid
    let st = first, polls = 0, bad = "";
    const t0 = Date.now();
    while (!["successful", "failed", "dismissed"].includes(st.doc && st.doc.status) && Date.now() - t0 < 60000) {
        await new Promise((r) => setTimeout(r, 50));
        st = await request(base, "GET", `/v1/jobs/${id}`);
        polls++;
        const v = validator(ajv, "job_status.schema.json");
        if (!bad && (st.status !== 200 || !v(st.doc))) bad = `poll ${polls}: HTTP ${st.status} ${describe(v.errors)}`;
    }
    if (bad) fail("live/poll", bad);
    else if (!st.doc || st.doc.status !== "successful") fail("live/poll", `ended ${st.doc && st.doc.status} after ${polls} polls`);
    else ok(`live/poll[${polls} polls]`);

    const cli = readJson(cliResult);
    expect(ajv, "live/results", await request(base, "GET", `/v1/jobs/${id}/results`), 200, "application/json",
        "result.schema.json", (r) => {
            const d = differs(r.doc, cli);
            return d ? `differs from railvib run's result at ${d}` : "";
        });
    expect(ajv, "live/results-csv-refused", await request(base, "GET", `/v1/jobs/${id}/results`, { headers: { Accept: "text/csv" } }),
        406, "application/problem+json", "problem.schema.json");
    expect(ajv, "live/list", await request(base, "GET", "/v1/jobs?limit=5"), 200, "application/json", "job_list.schema.json",
        (r) => (r.doc.jobs.some((j) => j.id === id) ? "" : "the job is not listed"));
    expect(ajv, "live/list-successful", await request(base, "GET", "/v1/jobs?status=successful"), 200, "application/json",
        "job_list.schema.json", (r) => (r.doc.jobs.every((j) => j.status === "successful") ? "" : "a job of another status is listed"));
    expect(ajv, "live/identical-from-store", await request(base, "POST", "/v1/jobs", { body: small, headers: json }), 201,
        "application/json", "job_status.schema.json",
        (r) => (r.doc.from_store === true && r.doc.status === "successful" ? "" : `from_store ${r.doc.from_store}, status ${r.doc.status}`));
    const idem = { ...json, "Idempotency-Key": `apitest-${process.pid}` };
    const changed = small.replace(/\}\s*$/, ', "notes": "idempotency"}');
    const i1 = await request(base, "POST", "/v1/jobs", { body: changed, headers: idem });
    const i2 = await request(base, "POST", "/v1/jobs", { body: changed, headers: idem });
    expect(ajv, "live/idempotent-retry", i2, 200, "application/json", "job_status.schema.json",
        (r) => (i1.doc && r.doc.id === i1.doc.id ? "" : `id ${r.doc.id}, first ${i1.doc && i1.doc.id}`));
    // DELETE answers by the job's state: 200 while it is queued or running, 204 once it
    // has finished. A small job may finish in the round trip, so the check waits for it
    // and takes the finished branch (tests/service/run.sh cancels a queued one).
    const gone = i1.doc ? i1.doc.id : id;
    for (const t0 = Date.now(); Date.now() - t0 < 60000; ) {
        const s = await request(base, "GET", `/v1/jobs/${gone}`);
        if (!s.doc || ["successful", "failed", "dismissed"].includes(s.doc.status)) break;
        await new Promise((r) => setTimeout(r, 50));
    }
    const del = await request(base, "DELETE", `/v1/jobs/${gone}`);
    if (del.status !== 204 || del.text !== "") fail("live/delete-finished", `HTTP ${del.status}, body ${del.text.slice(0, 120)}`);
    else ok("live/delete-finished");
    expect(ajv, "live/deleted-unknown", await request(base, "GET", `/v1/jobs/${gone}`), 404, "application/problem+json",
        "problem.schema.json");
    expect(ajv, "live/run", await request(base, "POST", "/v1/run", { body: small, headers: json }), 200, "application/json",
        "result.schema.json", (r) => {
            const d = differs(r.doc, cli);
            return d ? `differs from railvib run's result at ${d}` : "";
        });

    const problem = readJson(cliProblem);
    expect(ajv, "live/invalid-job", await request(base, "POST", "/v1/jobs", { body: readFileSync(badJob), headers: json }),
        problem.status, "application/problem+json", "problem.schema.json", (r) => {
            const d = differs(r.doc, problem);
            return d ? `differs from railvib run's problem at ${d}` : "";
        });
    expect(ajv, "live/malformed-json", await request(base, "POST", "/v1/run", { body: '{"kind": "greens",', headers: json }), 400,
        "application/problem+json", "problem.schema.json");
    expect(ajv, "live/unknown-job", await request(base, "GET", `/v1/jobs/${"0".repeat(32)}`), 404, "application/problem+json",
        "problem.schema.json");
    expect(ajv, "live/bad-query", await request(base, "GET", "/v1/jobs?status=finished"), 400, "application/problem+json",
        "problem.schema.json");
}

// ---- main -------------------------------------------------------------------------

const [cmd, ...args] = process.argv.slice(2);
try {
    switch (cmd) {
        case "schemas":
            cmdSchemas();
            break;
        case "valid":
        case "invalid":
            if (args.length < 2) throw new Error(`usage: ${cmd} NAME FILE...`);
            cmdValid(args[0], args.slice(1), cmd === "valid");
            break;
        case "by-kind":
            if (args.length < 2) throw new Error("usage: by-kind SUFFIX FILE...");
            cmdByKind(args[0], args.slice(1));
            break;
        case "openapi":
            if (args.length < 1) throw new Error("usage: openapi FILE [EXAMPLES_DIR]");
            cmdOpenapi(args[0], args[1]);
            break;
        case "requests":
            if (args.length !== 2) throw new Error("usage: requests OPENAPI DIR");
            cmdRequests(args[0], args[1]);
            break;
        case "accepts":
            if (args.length < 2) throw new Error("usage: accepts BASE_URL FILE...");
            await cmdAccepts(args[0], args.slice(1));
            break;
        case "live":
            if (args.length !== 6) throw new Error("usage: live BASE_URL JOB RESULT BAD_JOB PROBLEM OPENAPI");
            await cmdLive(...args);
            break;
        default:
            throw new Error("usage: check.mjs schemas|valid|invalid|by-kind|openapi|requests|accepts|live ...");
    }
} catch (e) {
    console.log(`FAIL api/check.mjs ${cmd || ""}: ${e.message}`);
    process.exit(2);
}
process.exit(failures > 0 ? 1 : 0);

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
//
// The root of the checkout is the current directory (run.sh cds there).

import Ajv2020 from "ajv/dist/2020.js";
import addFormats from "ajv-formats";
import { readFileSync, readdirSync, existsSync } from "node:fs";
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
        default:
            throw new Error("usage: check.mjs schemas|valid|invalid|by-kind|openapi ...");
    }
} catch (e) {
    console.log(`FAIL api/check.mjs ${cmd || ""}: ${e.message}`);
    process.exit(2);
}
process.exit(failures > 0 ? 1 : 0);

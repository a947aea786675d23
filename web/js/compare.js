/*
 * compare.js — legends for overlaid jobs, built from what differs between
 * their job documents ("speed 55.6 vs 83.3", "track type slab vs ballasted").
 *
 * Each document is flattened to leaf pointers; arrays of numbers count as one
 * leaf (summarised by their length and ends), so a different frequency list
 * reads as one difference, not a hundred. The members that differ are sorted
 * by how high in the document they sit and the first three name the job.
 */

function summarise(a)
{
    if (!a.length) return '[]';
    const f = v => (typeof v === 'number' ? Number(v.toPrecision(4)) : v);
    return a.length <= 4 ? `[${a.map(f).join(', ')}]` : `[${a.length}: ${f(a[0])}…${f(a[a.length - 1])}]`;
}

function flatten(v, path, out)
{
    if (Array.isArray(v) && v.every(e => typeof e === 'number' || typeof e === 'string')) {
        out.set(path, summarise(v));
    } else if (Array.isArray(v)) {
        out.set(path + '#', String(v.length));
        v.forEach((e, i) => flatten(e, `${path}/${i}`, out));
    } else if (v && typeof v === 'object') {
        for (const [k, e] of Object.entries(v)) if (k !== 'notes') flatten(e, `${path}/${k}`, out);
    } else {
        out.set(path, typeof v === 'number' ? String(Number(v.toPrecision(6))) : String(v));
    }
}

/* A short name for a pointer: its last two segments, array indices as "layer 1". */
function shortName(path)
{
    const parts = path.replace(/#$/, '').split('/').filter(Boolean);
    const named = [];
    for (let i = parts.length - 1; i >= 0 && named.length < 2; i--) {
        const p = parts[i];
        if (/^\d+$/.test(p) && i > 0) { named.unshift(`${parts[i - 1].replace(/s$/, '')} ${Number(p) + 1}`); i--; }
        else named.unshift(p);
    }
    let s = named.join(' ').replace(/_/g, ' ');
    if (path.endsWith('#')) s = 'number of ' + s;
    return s;
}

/* labels[i] for docs[i] (a document or null when unknown); ids name the jobs
 * whose documents are unknown or identical. */
export function diffLabels(docs, ids)
{
    const flat = docs.map(d => { const m = new Map(); if (d) flatten(d, '', m); return m; });
    const keys = new Set(flat.flatMap(m => [...m.keys()]));
    const differing = [...keys].filter(k => {
        const vals = flat.filter((m, i) => docs[i]).map(m => m.get(k) ?? '—');
        return new Set(vals).size > 1;
    }).sort((a, b) => a.split('/').length - b.split('/').length || a.localeCompare(b));
    /* a member whose parent count already differs adds nothing */
    const keep = differing.filter(k => !differing.some(p => p.endsWith('#') && k.startsWith(p.slice(0, -1) + '/')));
    return docs.map((d, i) => {
        if (!d) return `job ${ids[i]}`;
        if (!keep.length) return `job ${ids[i]} (same document)`;
        return keep.slice(0, 3).map(k => `${shortName(k)} ${flat[i].get(k) ?? '—'}`).join(', ') +
               (keep.length > 3 ? ', …' : '');
    });
}

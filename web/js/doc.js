/*
 * doc.js — JSON Pointers (RFC 6901) on plain objects, the names and units of
 * the job documents' fields, and the elastic-constant conversions of the
 * ground editor.
 */

export function parsePointer(p)
{
    if (p === '' || p === undefined) return [];
    return p.slice(1).split('/').map(s => s.replace(/~1/g, '/').replace(/~0/g, '~'));
}

export function pointer(parts) { return parts.map(s => '/' + String(s).replace(/~/g, '~0').replace(/\//g, '~1')).join(''); }

export function getAt(doc, p)
{
    let v = doc;
    for (const k of parsePointer(p)) {
        if (v === null || typeof v !== 'object') return undefined;
        v = v[k];
    }
    return v;
}

/* Sets (value !== undefined) or deletes the member at p, creating objects on the way. */
export function setAt(doc, p, value)
{
    const parts = parsePointer(p);
    let v = doc;
    for (let i = 0; i < parts.length - 1; i++) {
        if (v[parts[i]] === null || typeof v[parts[i]] !== 'object') v[parts[i]] = {};
        v = v[parts[i]];
    }
    const last = parts[parts.length - 1];
    if (value === undefined) {
        if (Array.isArray(v)) v.splice(Number(last), 1);
        else delete v[last];
    } else {
        v[last] = value;
    }
}

/* label, unit and a one-line hint per member name (the schemas' descriptions). */
export const FIELDS = {
    kind: ['Kind'],
    notes: ['Notes', '', 'free text, ignored by the computation'],
    thickness: ['Thickness', 'm'],
    youngs_modulus: ["Young's modulus E", 'Pa'],
    poisson_ratio: ['Poisson ratio ν', ''],
    shear_wave_speed: ['Shear wave speed', 'm/s'],
    compression_wave_speed: ['Compression wave speed', 'm/s'],
    density: ['Density ρ', 'kg/m³'],
    loss_factor: ['Loss factor η', ''],
    site: ['Site: the track on its foundation'],
    rail: ['Rail (both rails)'],
    railpad: ['Rail pads'],
    sleeper: ['Sleepers'],
    ballast: ['Ballast'],
    embankment: ['Embankment'],
    slab: ['Slab'],
    grid: ['Moving-frame FFT grid', '', 'leave it out and railvib chooses one'],
    elements: ['Elements of the chain'],
    receivers: ['Receivers (ground points in the section x = 0)'],
    receiver: ['Receiver'],
    axles: ['Axles'],
    components: ['Components', '', 'u along the track, v lateral, w vertical'],
    profiles: ['Profiles'],
    types: ['Wave types'],
    values: ['Values'],
    train: ['Train'],
    frequency_range: ['One-third octave bands', 'Hz'],
    pass_by_time: ['Pass-by time', 's', 'leave it out for train length / speed'],
    tyre: ['Wheel profile (Hertz constant)'],
    nodes_per_band: ['Frequency nodes per band', '', 'even, 2 to 16'],
    roughness: ['Roughness'],
    mass: ['Mass', 'kg/m'],
    bending_stiffness: ['Bending stiffness EI', 'N m²'],
    stiffness: ['Stiffness', 'N/m per m'],
    contact_width: ['Contact width 2b', 'm', 'width of the strip on which the track presses on the ground'],
    contact: ['Contact', '', 'centre line: the ground under the track centre (thesis eq 5.35); strip mean: averaged over the strip, always passive'],
    top_width: ['Top width', 'm'],
    height: ['Height', 'm'],
    speed: ['Speed', 'm/s'],
    speeds: ['Speeds', 'm/s'],
    load_frequency: ['Load frequency', 'Hz', '0: constant (quasi-static) loads'],
    max_frequency: ['Highest frequency', 'Hz'],
    min_frequency: ['Lowest frequency', 'Hz'],
    n_frequencies: ['Number of frequencies', ''],
    frequencies: ['Frequencies', 'Hz'],
    frequency: ['Frequency', 'Hz'],
    wavenumbers: ['Wavenumbers', 'rad/m'],
    position: ['Position at t = 0', 'm'],
    load: ['Load', 'N'],
    y: ['y, lateral offset', 'm'],
    z: ['z, depth', 'm'],
    half_length: ['Half length', 'm'],
    half_width: ['Half width', 'm'],
    tolerance: ['Tolerance', ''],
    direction: ['Direction', '', 'vertical or lateral'],
    receiver_depth: ['Receiver depth', 'm'],
    n: ['Points n', ''],
    dbeta: ['Wavenumber step Δβ', 'rad/m'],
    node: ['Node', ''],
    nodes: ['Nodes', ''],
    count: ['Count', ''],
    vehicle: ['Vehicle'],
    preset: ['Preset'],
    wavelength: ['Wavelength', 'm'],
    level: ['Level', 'dB re 1 µm'],
    wavenumber: ['Wavenumber', 'cycle/m'],
    psd: ['PSD', 'm²/(cycle/m)'],
};

export function fieldLabel(name)
{
    const f = FIELDS[name];
    if (!f) return String(name).replace(/_/g, ' ');
    return f[1] ? `${f[0]} (${f[1]})` : f[0];
}

export function fieldHint(name) { return (FIELDS[name] && FIELDS[name][2]) || ''; }

/* E, ν, ρ → undamped shear and compression wave speeds (m/s). */
export function speedsFromModuli(E, nu, rho)
{
    const G = E / (2 * (1 + nu));
    const M = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
    return {cs: Math.sqrt(G / rho), cp: Math.sqrt(M / rho)};
}

/* cs, cp, ρ → E, ν (the inverse of speedsFromModuli). */
export function moduliFromSpeeds(cs, cp, rho)
{
    const G = rho * cs * cs;
    const r = cp * cp / (cs * cs);
    const nu = (r - 2) / (2 * (r - 1));
    return {E: 2 * G * (1 + nu), nu};
}

/* A number rounded to 6 significant digits (conversions should not print 17). */
export function round6(v) { return Number(v.toPrecision(6)); }

/* A deep copy of a JSON value. */
export const clone = v => (v === undefined ? undefined : JSON.parse(JSON.stringify(v)));

// The course site's formulas drawn when the site is built: MathJax (npm's `mathjax`, a local
// copy in node_modules) turns each formula Sphinx wrote for MathJax, \(...\) in
// <span class="math"> and \[...\] (or an amsmath environment) in <div class="math"> (also
// a notebook's formula output, <div class="output text_latex math">), into SVG with its
// MathML beside it for screen readers (MathJax's assistive MathML). The pages then load no
// script for their formulas and nothing from the network.
//
//   node jerie_math.mjs NODE_MODULES < list of HTML files (one a line)
//
// Each file is rewritten in place: its formulas as <mjx-container> elements, the glyphs they
// share and the pictures of the formulas that recur once per page (a hidden <svg> of
// definitions), the rules of MathJax's SVG stylesheet that apply to the page in <head>. The
// markup of a formula is kept to what the browser draws and a screen reader reads (compact(),
// flatten()): a page of many formulas stays light. A page with nothing left to draw is left
// as it is (a rebuild that did not write it again). A formula MathJax cannot read stops the
// run, naming the file and the formula.
import {readFileSync, writeFileSync} from "node:fs";
import {pathToFileURL} from "node:url";

const modules = process.argv[2];
const files = readFileSync(0, "utf-8").split("\n").filter((line) => line.trim());
const {init} = await import(pathToFileURL(`${modules}/mathjax/node-main.mjs`).href);
const {default: postcss} = await import(pathToFileURL(`${modules}/postcss/lib/postcss.mjs`).href);
const MathJax = await init({
  loader: {load: ["input/tex", "output/svg", "a11y/assistive-mml"]},
  tex: {packages: {"[+]": ["ams"]}, formatError: (jax, error) => { throw error; }},
  svg: {fontCache: "global", displayOverflow: "scroll", linebreaks: {inline: false}},
});
const adaptor = MathJax.startup.adaptor;
const INLINE = /<span class="math notranslate nohighlight">\\\(([\s\S]*?)\\\)<\/span>/g;
// a display formula of the text, or a formula output of a cell (SymPy's text/latex): its
// classes, its other attributes, its TeX (not yet drawn: no <mjx-container> in it)
const DISPLAY = /<div class="((?:[\w-]+ )*math notranslate nohighlight)"([^>]*)>((?:(?!<mjx-container|<\/div>)[\s\S])*)<\/div>/g;
const ENTITIES = {"&amp;": "&", "&lt;": "<", "&gt;": ">", "&quot;": '"', "&nbsp;": "\u00a0"};
const unescape = (text) => text.replace(/&(amp|lt|gt|quot|nbsp|#\d+|#x[\da-fA-F]+);/g, (e) =>
  ENTITIES[e] || String.fromCodePoint(e[2] === "x" ? parseInt(e.slice(3), 16) : parseInt(e.slice(2))));

// the picture of a drawn formula: its <svg> tag, the content of its one group (flipped: y up)
const PICTURE = /(<mjx-container[^>]*><svg[^>]*>)<g transform="scale\(1,-1\)">((?:(?!<mjx-container)[\s\S])*?)<\/g><\/svg>(?=<mjx-assistive-mml)/g;

// what only MathJax's own scripts read (the page has none): left out of the page
const UNREAD = /^data-(latex|mml-node|c|mjx-texclass|break-align|semantic-[a-z-]+)$/;
// what an HTML page needs not say of its SVG and MathML (the parser knows their namespaces;
// the picture is hidden from screen readers, which read the MathML; no stylesheet reads the
// container's class or an inline formula's display): left out
const NEEDLESS = {"svg": [["xmlns"], ["xmlns:xlink"], ["role"], ["focusable"]],
                  "math": [["xmlns"]], "mjx-container": [["class", "MathJax"]],
                  "mjx-assistive-mml": [["unselectable"], ["display", "inline"]]};
const needless = (kind, name, value) => (NEEDLESS[kind] || []).some(
  ([unread, only]) => unread === name && (only === undefined || only === value));
// the attributes MathJax repeats on every formula, given once in the page's stylesheet
const SHARED = `
mjx-container[jax="SVG"] { position: relative; }
mjx-container[jax="SVG"] > svg { fill: currentColor; stroke: currentColor; stroke-width: 0; }
`;

// A drawn formula as the page keeps it: without what only MathJax's scripts read, with SVG
// 2's href for xlink:href, the colour and stroke of every formula and its container's
// position: relative in the page's stylesheet (SHARED), and its picture flat (flatten()).
function compact(node) {
  const kind = adaptor.kind(node);
  for (const {name, value} of adaptor.allAttributes(node)) {
    if (UNREAD.test(name) || needless(kind, name, value)) {
      adaptor.removeAttribute(node, name);
    }
  }
  if (kind === "mjx-container") {
    if (adaptor.getAttribute(node, "style") === "position: relative;") {
      adaptor.removeAttribute(node, "style");
    }
    if (adaptor.getAttribute(node, "display") !== "true") {
      adaptor.removeAttribute(node, "overflow");    // only a display formula scrolls
    }
  } else if (kind === "use" && adaptor.getAttribute(node, "xlink:href")) {
    adaptor.setAttribute(node, "href", adaptor.getAttribute(node, "xlink:href"));
    adaptor.removeAttribute(node, "xlink:href");
  }
  for (const child of adaptor.childNodes(node)) {
    if (!adaptor.kind(child).startsWith("#")) compact(child);
  }
  if (kind === "svg" && adaptor.kind(adaptor.parent(node)) === "mjx-container") {
    const top = adaptor.childNodes(node).find((child) => adaptor.kind(child) === "g");
    if (top && adaptor.getAttribute(top, "stroke") === "currentColor") {
      for (const name of ["stroke", "fill", "stroke-width"]) adaptor.removeAttribute(top, name);
      flatten(top);
    }
  }
  return node;
}

// MathJax's transforms are translations and scalings: [sx, sy, tx, ty], x' = sx x + tx
const IDENTITY = [1, 1, 0, 0];
const compose = (m, n) => [m[0] * n[0], m[1] * n[1], m[0] * n[2] + m[2], m[1] * n[3] + m[3]];

function parse(transform) {
  let m = IDENTITY;
  const rest = transform.replace(/(translate|scale)\(\s*([-\d.e]+)(?:[\s,]+([-\d.e]+))?\s*\)/g,
    (whole, kind, a, b) => {
      const x = Number(a);
      const y = b === undefined ? (kind === "scale" ? x : 0) : Number(b);
      m = compose(m, kind === "scale" ? [x, y, 0, 0] : [1, 1, x, y]);
      return "";
    });
  return rest.trim() ? null : m;      // anything else (a rotation, a matrix): not flattened
}

// a position to MathJax's unit (a thousandth of an em), a scale to a thousandth
const unit = (v) => String(Math.round(v) || 0);
const fine = (v) => String(Math.round(v * 1000) / 1000);

function serialize(m) {
  const move = m[2] || m[3] ? `translate(${unit(m[2])}${Math.round(m[3]) ? `,${unit(m[3])}` : ""})` : "";
  const scale = m[0] === 1 && m[1] === 1 ? ""
    : m[0] === m[1] ? `scale(${fine(m[0])})` : `scale(${fine(m[0])},${fine(m[1])})`;
  return [move, scale].filter(Boolean).join(" ");
}

function place(node, m) {
  const transform = serialize(m);
  if (adaptor.kind(node) === "use" && m[0] === 1 && m[1] === 1 && !adaptor.getAttribute(node, "x")
      && !adaptor.getAttribute(node, "y")) {
    adaptor.removeAttribute(node, "transform");
    if (Math.round(m[2])) adaptor.setAttribute(node, "x", unit(m[2]));
    if (Math.round(m[3])) adaptor.setAttribute(node, "y", unit(m[3]));
  } else if (adaptor.kind(node) === "rect" && m[0] > 0 && m[1] > 0) {
    adaptor.removeAttribute(node, "transform");
    for (const [name, size, i] of [["x", "width", 0], ["y", "height", 1]]) {
      const at = Number(adaptor.getAttribute(node, name) || 0);
      adaptor.setAttribute(node, name, fine(m[i] * at + m[i + 2]));
      adaptor.setAttribute(node, size, fine(m[i] * Number(adaptor.getAttribute(node, size))));
    }
  } else if (!transform) {
    adaptor.removeAttribute(node, "transform");
  } else if (adaptor.kind(node) === "svg") {      // a nested <svg> takes no transform
    return wrap(node, m);
  } else {
    adaptor.setAttribute(node, "transform", transform);
  }
  return node;
}

// ``node`` inside a group that moves it by ``m``
function wrap(node, m) {
  const group = adaptor.node("g", {transform: serialize(m)});
  adaptor.insert(group, node);
  adaptor.append(group, node);
  return group;
}

// A formula's picture flat: every group that only moves or scales what it holds dissolved
// (MathJax nests one for every node of the MathML), each glyph (<use>), bar (<rect>) or
// inner picture placed on its own (a glyph by its x and y where it is not scaled), and a
// group that draws nothing left out.
function flatten(top) {
  const leaves = [];
  const walk = (group, m) => {
    for (const child of [...adaptor.childNodes(group)]) {
      const kind = adaptor.kind(child);
      if (kind.startsWith("#")) continue;
      const own = parse(adaptor.getAttribute(child, "transform") || "");
      if (own === null) {                     // kept as it is, inside the moves around it
        leaves.push(serialize(m) ? wrap(child, m) : child);
        continue;
      }
      const here = compose(m, own);
      const names = adaptor.allAttributes(child).map((a) => a.name);
      if (kind === "g" && names.every((name) => name === "transform")) {
        walk(child, here);
      } else {
        if (kind === "g") flatten(child);
        leaves.push(place(child, here));
      }
    }
  };
  walk(top, IDENTITY);
  for (const child of [...adaptor.childNodes(top)]) adaptor.remove(child);
  for (const leaf of leaves) {
    if (adaptor.parent(leaf)) adaptor.remove(leaf);
    adaptor.append(top, leaf);
  }
}

async function draw(tex, display, file) {
  try {
    const node = await MathJax.tex2svgPromise(unescape(tex), {display});
    return adaptor.outerHTML(compact(node)).replace(/(<(use|rect)\b[^>]*)><\/\2>/g, "$1/>");
  } catch (error) {
    console.error(`jerie_math: ${file}: MathJax cannot draw ${JSON.stringify(tex.slice(0, 200))}: ${error.message}`);
    process.exit(1);
  }
}

// The rules of MathJax's stylesheet that may apply to ``page``: those with a selector whose
// MathJax elements and attributes (mjx-break, [data-sre-...]) are all in the page, and the
// font of the line breaks where there are any (MathJax's stylesheet serves every feature of
// its scripts: the menus, the explorer, errors, line breaking). Parsed by postcss.
function usedRules(css, page) {
  const present = (selector) => [...selector.matchAll(/\b(mjx-[a-z-]+|foreignObject)\b/g)]
    .every((m) => page.includes(`<${m[1]}`))
    && [...selector.matchAll(/\[([\w-]+)/g)].every((m) => page.includes(` ${m[1]}=`));
  const keep = (container) => container.each((node) => {
    if (node.type === "comment") {
      node.remove();
    } else if (node.type === "atrule" && node.name === "media") {
      keep(node);
      if (!node.nodes.length) node.remove();
    } else if (node.type === "atrule" && node.name === "font-face") {
      if (!page.includes("<mjx-break")) node.remove();
    } else if (node.type === "rule" && !node.selectors.some(present)) {
      node.remove();
    }
  });
  const root = postcss.parse(css);
  keep(root);
  return root.toString();
}

async function replaceAsync(text, pattern, replacer) {
  const parts = [];
  let last = 0;
  for (const match of text.matchAll(pattern)) {
    parts.push(text.slice(last, match.index), await replacer(...match));
    last = match.index + match[0].length;
  }
  parts.push(text.slice(last));
  return parts.join("");
}

let formulas = 0;
for (const file of files) {
  const page = readFileSync(file, "utf-8");
  if (page.search(DISPLAY) < 0 && page.search(INLINE) < 0) continue;
  const fontCache = MathJax.startup.output.fontCache;
  fontCache.clearCache();
  let out = await replaceAsync(page, DISPLAY, async (whole, classes, attributes, body) => {
    const eqno = (body.match(/<span class="eqno">[\s\S]*?<\/span>\s*<\/span>|<span class="eqno">[\s\S]*?<\/span>/) || [""])[0];
    const tex = body.replace(eqno, "");
    const segments = [...tex.matchAll(/\\\[([\s\S]*?)\\\]/g)].map((m) => m[1]);
    const drawn = [];
    for (const segment of (segments.length ? segments : [tex])) {
      drawn.push(await draw(segment, true, file));
      formulas += 1;
    }
    return `<div class="${classes}"${attributes}>${eqno}${drawn.join("")}</div>`;
  });
  out = await replaceAsync(out, INLINE, async (whole, tex) => {
    formulas += 1;
    return `<span class="math notranslate nohighlight">${await draw(tex, false, file)}</span>`;
  });
  // the glyphs the page's formulas use, once, as MathJax keeps them in a browser, each
  // named by a short id of its own (MathJax's names its font and the character)
  let defs = adaptor.outerHTML(fontCache.getCache());
  const ids = new Map([...defs.matchAll(/ id="(MJX-[^"]+)"/g)].map((m, i) => [m[1], `J${i.toString(36)}`]));
  const rename = (text) => text.replace(/( id="|href="#)(MJX-[^"]+)"/g, (whole, before, id) =>
    ids.has(id) ? `${before}${ids.get(id)}"` : whole);
  defs = rename(defs);
  out = rename(out);
  // a picture that recurs on the page (the same formula again), once among the definitions
  const seen = new Map();
  for (const [, , picture] of out.matchAll(PICTURE)) seen.set(picture, (seen.get(picture) || 0) + 1);
  const shared = new Map([...seen].filter(([picture, n]) => n > 1 && picture.length > 60)
    .map(([picture], i) => [picture, `F${i.toString(36)}`]));
  out = out.replace(PICTURE, (whole, svg, picture) =>
    shared.has(picture) ? `${svg}<use href="#${shared.get(picture)}"/></svg>` : whole);
  defs = defs.replace("</defs>", [...shared].map(([picture, id]) =>
    `<g id="${id}" transform="scale(1,-1)">${picture}</g>`).join("") + "</defs>");
  const glyphs = `<svg id="MJX-SVG-global-cache" xmlns="http://www.w3.org/2000/svg" ` +
                 `style="display: none" aria-hidden="true">${defs}</svg>`;
  const css = usedRules(adaptor.textContent(MathJax.svgStylesheet()), out);
  const style = `<style id="MJX-SVG-styles">${css}${SHARED}</style>`;
  out = out.replace("</head>", `${style}\n</head>`)
           .replace(/<body([^>]*)>/, (body) => `${body}\n${glyphs}`);
  writeFileSync(file, out);
}
console.log(`jerie_math: ${formulas} formulas drawn`);

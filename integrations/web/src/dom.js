// Small DOM helpers for the panel: labelled inputs with tooltips.
export function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'on') for (const [ev, fn] of Object.entries(v)) e.addEventListener(ev, fn);
    else if (k === 'dataset') Object.assign(e.dataset, v);
    else if (v !== undefined && v !== null && v !== false) e.setAttribute(k, v === true ? '' : v);
  }
  e.append(...children.filter((c) => c != null));
  return e;
}

// A row: label, then the control. `tip` is the tooltip on both.
export function row(label, tip, control) {
  return el('label', { class: 'row', title: tip }, el('span', {}, label), control);
}

// A number input (and a range slider beside it when min and max are given); onChange(value) fires
// on every valid change.
export function numberInput({ value, min, max, step = 'any', integer = false, name, onChange }) {
  const parse = (s) => (integer ? Number.parseInt(s, 10) : Number.parseFloat(s));
  const num = el('input', { type: 'number', value: String(value), min, max, step, name });
  const wrap = el('span', { class: 'num' });
  let slider = null;
  const emit = (s) => {
    const v = parse(s);
    if (Number.isFinite(v)) onChange(v);
  };
  num.addEventListener('input', () => {
    if (slider) slider.value = num.value;
    emit(num.value);
  });
  if (min !== undefined && max !== undefined) {
    slider = el('input', { type: 'range', min, max, step: step === 'any' ? (max - min) / 200 : step, value: String(value) });
    slider.addEventListener('input', () => {
      num.value = slider.value;
      emit(slider.value);
    });
    wrap.append(slider);
  }
  wrap.append(num);
  return wrap;
}

export function select(options, value, onChange, name) {
  const s = el('select', { name }, ...options.map(([v, text]) => el('option', { value: v, selected: v === value }, text)));
  s.addEventListener('change', () => onChange(s.value));
  return s;
}

export function button(text, tip, onClick, attrs = {}) {
  return el('button', { type: 'button', title: tip, ...attrs, on: { click: onClick } }, text);
}

// The page of cohort.html: per measure, its distribution in each group (a Plotly strip plot:
// every subject a point, the group's mean a bar; a click opens that subject's report.html),
// and the subjects' table with each failed subject's reason. The data comes from the C++ side
// (src/cohort/gather.cpp) in <script id="rvmedial-data">. With #selftest in the address the
// page writes what it drew into <pre id="selftest"> (tests/cohort/ read it).
import Plotly from 'plotly.js-basic-dist-min';

const errors = [];
window.addEventListener('error', (e) => errors.push(String(e.message || e)));

const data = JSON.parse(document.getElementById('rvmedial-data').textContent);
const subjects = data.subjects;
const groups = [...new Set(subjects.map((s) => s.group || '(no group)'))];
const failed = subjects.filter((s) => !s.ok);
document.getElementById('summary').textContent =
  `${subjects.length} subjects in ${groups.length} group(s); ${failed.length} failed.`;

const drawn = [];
const colours = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b'];
const plots = document.getElementById('plots');
// A strip plot per measure: per group, its subjects as points spread a little sideways (in
// the order listed, so the page is the same every time) and a bar at the group's mean.
// (Plotly's basic bundle, which the page embeds, has scatter traces but no box plots.)
for (const metric of data.metrics) {
  const traces = [], means = [];
  groups.forEach((group, gi) => {
    const members = subjects.filter((s) => (s.group || '(no group)') === group &&
                                           Number.isFinite(s.values[metric.key]));
    if (!members.length) return;
    const y = members.map((s) => s.values[metric.key]);
    traces.push({
      type: 'scatter', mode: 'markers', name: group,
      x: members.map((_, k) => gi + (k - (members.length - 1) / 2) * Math.min(0.08, 0.6 / members.length)),
      y, text: members.map((s) => s.subject), customdata: members.map((s) => s.report),
      marker: { size: 8, color: colours[gi % colours.length] },
      hovertemplate: '%{text}: %{y}<extra></extra>',
    });
    const mean = y.reduce((a, b) => a + b, 0) / y.length;
    means.push({
      type: 'scatter', mode: 'lines', x: [gi - 0.3, gi + 0.3], y: [mean, mean],
      line: { color: colours[gi % colours.length], width: 2 }, hoverinfo: 'skip',
    });
  });
  if (!traces.length) continue;
  const div = document.createElement('div');
  div.className = 'plot';
  plots.appendChild(div);
  Plotly.newPlot(div, [...traces, ...means], {
    title: { text: metric.label, font: { size: 13 } }, showlegend: false,
    margin: { l: 50, r: 10, t: 36, b: 30 },
    xaxis: { tickvals: groups.map((_, gi) => gi), ticktext: groups, range: [-0.6, groups.length - 0.4],
             zeroline: false },
  }, { displayModeBar: false, responsive: true });
  div.on('plotly_click', (e) => {
    const report = e.points[0] && e.points[0].customdata;
    if (report) window.open(report, '_blank');
  });
  drawn.push({ key: metric.key, traces: traces.length,
               points: traces.reduce((n, t) => n + t.y.length, 0) });
}

const table = document.getElementById('subjects');
const head = table.insertRow();
for (const h of ['subject', 'group', 'status', 'EDV (ml)', 'ESV (ml)', 'EF']) {
  const th = document.createElement('th');
  th.textContent = h;
  head.appendChild(th);
}
for (const s of subjects) {
  const row = table.insertRow();
  const name = row.insertCell();
  if (s.report) {
    const a = document.createElement('a');
    a.href = s.report;
    a.textContent = s.subject;
    name.appendChild(a);
  } else {
    name.textContent = s.subject;
  }
  row.insertCell().textContent = s.group;
  const status = row.insertCell();
  status.textContent = s.ok ? 'ok' : `failed: ${s.error}`;
  if (!s.ok) status.className = 'failed';
  const v = s.values;
  for (const [key, digits] of [['edv_ml', 1], ['esv_ml', 1], ['ef', 3]])
    row.insertCell().textContent = Number.isFinite(v[key]) ? v[key].toFixed(digits) : '';
}

if (location.hash.includes('selftest'))
  document.getElementById('selftest').textContent = JSON.stringify({ errors, plots: drawn,
    rows: table.rows.length - 1 });

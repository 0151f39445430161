// Rolling time series (uPlot): a fixed window of the newest samples per chart.
import uPlot from "uplot";

const COLORS = ["#1565c0", "#ef6c00", "#2e7d32", "#6a1b9a", "#c62828", "#00838f", "#795548"];

export class Chart {
  constructor(parent, title, seriesNames, window = 600) {
    this.window = window;
    this.names = seriesNames;
    this.data = [[], ...seriesNames.map(() => [])];
    this.drawnSamples = 0;  // samples in the data of the last redraw
    this.dirty = false;
    const div = document.createElement("div");
    div.className = "chart";
    div.dataset.title = title;
    parent.appendChild(div);
    this.plot = new uPlot({
      title, width: 560, height: 200,
      scales: { x: { time: false } },
      axes: [{ label: "emulated time (s)" }, {}],
      series: [{}, ...seriesNames.map((label, i) => ({ label, stroke: COLORS[i % COLORS.length], width: 1 }))],
    }, this.data, div);
  }

  push(t, values) {
    this.data[0].push(t);
    values.forEach((v, i) => this.data[i + 1].push(v));
    if (this.data[0].length > this.window) for (const s of this.data) s.shift();
    this.dirty = true;
  }

  clear() {
    for (const s of this.data) s.length = 0;
    this.dirty = true;
  }

  draw() {
    if (!this.dirty) return;
    this.dirty = false;
    this.plot.setData(this.data);
    this.drawnSamples = this.data[0].length;
  }
}

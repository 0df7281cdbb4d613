"""plan.html: the plan's layers as a plotly figure in one self-contained file.

Plotly (maintained, MIT) is chosen because ``write_html(include_plotlyjs=True)`` inlines its whole
JS bundle, so the page opens from a file with no network, and it gives 3-D meshes with per-trace
legends (click to hide a layer), orbit/zoom and hover without any hand-written JS. The page
records its own state for tests and users: ``body[data-vcpp-rendered]`` (traces drawn) and
``body[data-vcpp-errors]`` (every console error / uncaught exception), and shows an error banner
when the plot could not be drawn (e.g. no WebGL)."""

from __future__ import annotations

import numpy as np

from vcpp.view.layers import CLASSES, Layers, summary_lines

PATH_COLOURS = ("#1f77b4", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f")

ERROR_HOOK = """<script>
(function () {
  var errors = [];
  function note(msg) { errors.push(String(msg)); document.documentElement.dataset.vcppErrors = errors.join(" | "); }
  var original = console.error;
  console.error = function () { note(Array.prototype.join.call(arguments, " ")); original.apply(console, arguments); };
  window.addEventListener("error", function (e) { note(e.message || e); });
  window.addEventListener("unhandledrejection", function (e) { note(e.reason); });
})();
</script>"""

POST_SCRIPT = """
var plot = document.getElementById('{plot_id}');
var gl = document.createElement('canvas').getContext('webgl');
document.body.dataset.vcppRendered = gl ? String(plot.data.length) : '0';
if (!gl) {
  var banner = document.createElement('p');
  banner.textContent = 'This browser has no WebGL, so the 3-D plan cannot be drawn; open plan.glb instead.';
  banner.style = 'color:#b00;font:16px sans-serif;padding:1em';
  document.body.prepend(banner);
}
"""


def _mesh(vertices: np.ndarray, faces: np.ndarray, **style):
    import plotly.graph_objects as go

    return go.Mesh3d(x=vertices[:, 0], y=vertices[:, 1], z=vertices[:, 2], i=faces[:, 0], j=faces[:, 1],
                     k=faces[:, 2], flatshading=True, showlegend=True, hoverinfo="name", **style)


def figure(layers: Layers):
    """The plotly figure: one legend entry per layer and per coverage class."""
    import plotly.graph_objects as go

    traces = [_mesh(layers.targets.vertices, layers.targets.faces, name="target", color="#bbbbbb", opacity=0.25)]
    if layers.obstacles is not None:
        traces.append(_mesh(layers.obstacles.vertices, layers.obstacles.faces, name="obstacles",
                            color="#6b7b8c", opacity=0.6))
    for k, (label, colour) in enumerate(CLASSES):
        tris = layers.patches_m[layers.patch_class == k]
        if len(tris):
            faces = np.arange(3 * len(tris)).reshape(-1, 3)
            noun = "patch" if len(tris) == 1 else "patches"
            traces.append(_mesh(tris.reshape(-1, 3), faces, name=f"{label}: {len(tris)} {noun}", color=colour))
    traces += _camera_traces(layers)
    for s, (path, label) in enumerate(zip(layers.paths_m, layers.path_names)):
        length = float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())
        name = f"{label}: {length:.1f} m"
        traces.append(go.Scatter3d(x=path[:, 0], y=path[:, 1], z=path[:, 2], mode="lines", name=name,
                                   line=dict(color=PATH_COLOURS[s % len(PATH_COLOURS)], width=5)))
    if len(layers.homes_m):
        h = layers.homes_m
        text = ["home"] if len(h) == 1 else [f"home {k + 1}" for k in range(len(h))]
        traces.append(go.Scatter3d(x=h[:, 0], y=h[:, 1], z=h[:, 2], mode="markers+text", text=text,
                                   name="home", marker=dict(symbol="diamond", size=8, color="black")))
    fig = go.Figure(traces)
    title = "<br>".join(summary_lines(layers.summary))
    fig.update_layout(title=dict(text=title, x=0.01, font=dict(size=14)), margin=dict(l=0, r=0, t=70, b=0),
                      legend=dict(x=0.0, y=0.92, bgcolor="rgba(255,255,255,0.8)"),
                      scene=dict(aspectmode="data", xaxis_title="east (m)", yaxis_title="north (m)",
                                 zaxis_title="up (m)"), paper_bgcolor="white")
    return fig


def _camera_traces(layers: Layers) -> list:
    import plotly.graph_objects as go

    f = layers.frustums_m
    n = len(f)
    if n == 0:
        return []
    from plotly.colors import sample_colorscale

    edges = [0, 1, 2, 0, 3, 4, 0, 1, 4, 3, 2]  # apex, corners and the edges between them
    colours = sample_colorscale("Viridis", list(np.linspace(0.0, 1.0, n)) if n > 1 else [0.0])
    name = f"camera frustums ({n}), colour = visiting order (purple first)"
    lines = [go.Scatter3d(x=f[v][edges, 0], y=f[v][edges, 1], z=f[v][edges, 2], mode="lines",
                          hoverinfo="skip", line=dict(color=colours[v], width=3), name=name,
                          legendgroup="frustums", showlegend=v == 0) for v in range(n)]
    p = layers.positions_m
    labels = go.Scatter3d(x=p[:, 0], y=p[:, 1], z=p[:, 2], mode="markers+text",
                          text=[str(k + 1) for k in range(n)], textposition="top center",
                          marker=dict(size=3, color="#333333"), name="viewpoints, numbered in visiting order")
    return [*lines, labels]


def page(layers: Layers) -> str:
    """The complete HTML text (plotly.js inlined)."""
    html = figure(layers).to_html(include_plotlyjs=True, full_html=True, post_script=POST_SCRIPT,
                                  config={"displaylogo": False}, default_width="100%", default_height="100vh")
    return html.replace("<head>", "<head>\n" + ERROR_HOOK, 1)

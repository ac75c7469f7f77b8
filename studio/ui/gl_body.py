"""GL items that draw the character: instanced lit capsules (`BodyItem`) with their soft contact
shadow, and the ground (`GroundItem`: a floor with a 0.5 m grid that fades out with distance).

One unit capsule mesh (two hemispheres; the vertex shader places each end at its point with its
radius) is drawn once per figure with one instance per capsule, so a new pose uploads only the
(N, 12) instance array: start, end, two radii and a colour per capsule. The shadow is one instanced
quad per contact point, darker and tighter the nearer the point is to the ground. Shader programs
and the mesh live once per GL share group (the app shares all contexts: AA_ShareOpenGLContexts).
"""
from __future__ import annotations

import ctypes

import numpy as np
from OpenGL import GL
from PySide6.QtGui import QOpenGLContext
from pyqtgraph.opengl import GLGraphicsItem

CAPSULE_VS = """
#version 330
layout(location = 0) in vec4 a_vertex;  // unit-sphere point; w: 0 on the start cap, 1 on the end cap
layout(location = 1) in vec3 a_start;
layout(location = 2) in vec3 a_end;
layout(location = 3) in vec2 a_radii;
layout(location = 4) in vec4 a_color;
uniform mat4 u_mvp;
uniform mat4 u_modelview;
out vec3 v_normal;
out float v_up;
out vec4 v_color;
void main() {
    vec3 axis = a_end - a_start;
    float len = length(axis);
    vec3 z = len > 1e-6 ? axis / len : vec3(0.0, 0.0, 1.0);
    vec3 x = normalize(cross(abs(z.z) < 0.9 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0), z));
    vec3 n = mat3(x, cross(z, x), z) * a_vertex.xyz;
    vec3 p = mix(a_start, a_end, a_vertex.w) + mix(a_radii.x, a_radii.y, a_vertex.w) * n;
    gl_Position = u_mvp * vec4(p, 1.0);
    v_normal = mat3(u_modelview) * n;
    v_up = n.z;
    v_color = a_color;
}
"""
CAPSULE_FS = """
#version 330
in vec3 v_normal;
in float v_up;
in vec4 v_color;
uniform float u_alpha;
uniform int u_lit;
out vec4 frag;
void main() {
    if (u_lit == 0) { frag = vec4(v_color.rgb, v_color.a * u_alpha); return; }
    vec3 n = normalize(v_normal);
    vec3 key = normalize(vec3(-0.45, 0.65, 0.6));   // view space: upper left, in front
    vec3 fill = normalize(vec3(0.7, 0.05, 0.7));
    float diffuse = 0.62 * max(dot(n, key), 0.0) + 0.2 * max(dot(n, fill), 0.0);
    vec3 ambient = mix(vec3(0.26, 0.25, 0.24), vec3(0.42, 0.44, 0.49), 0.5 + 0.5 * v_up);
    float h = max(dot(n, normalize(key + vec3(0.0, 0.0, 1.0))), 0.0);
    h *= h; h *= h; h *= h; h *= h; h *= h;  // h^32 by squaring: pow() is dear in a software renderer
    float spec = 0.22 * h;
    float edge = 1.0 - max(n.z, 0.0);
    float rim = 0.16 * edge * edge * edge;
    frag = vec4(v_color.rgb * (ambient + diffuse) + spec + rim * vec3(0.6, 0.7, 0.9), v_color.a * u_alpha);
}
"""
SHADOW_VS = """
#version 330
layout(location = 0) in vec2 a_corner;
layout(location = 1) in vec4 a_blob;  // centre x, y on the ground, radius, darkness
uniform mat4 u_mvp;
out vec2 v_corner;
out float v_darkness;
void main() {
    gl_Position = u_mvp * vec4(a_blob.xy + a_corner * a_blob.z, 0.002, 1.0);
    v_corner = a_corner;
    v_darkness = a_blob.w;
}
"""
SHADOW_FS = """
#version 330
in vec2 v_corner;
in float v_darkness;
out vec4 frag;
void main() {
    float fall = max(1.0 - dot(v_corner, v_corner), 0.0);
    frag = vec4(0.0, 0.0, 0.0, v_darkness * fall * fall);
}
"""
GROUND_VS = """
#version 330
layout(location = 0) in vec2 a_corner;
uniform mat4 u_mvp;
uniform vec3 u_centre;
uniform float u_extent;
out vec2 v_ground;
void main() {
    v_ground = u_centre.xy + a_corner * u_extent;
    gl_Position = u_mvp * vec4(v_ground, 0.0, 1.0);
}
"""
GROUND_FS = """
#version 330
in vec2 v_ground;
uniform vec3 u_centre;
uniform float u_extent;
uniform vec4 u_floor;
uniform vec4 u_line;
uniform vec4 u_background;
uniform float u_spacing;
out vec4 frag;
void main() {
    if (!gl_FrontFacing) discard;  // seen from below: no floor
    vec2 cell = v_ground / u_spacing;
    vec2 width = fwidth(cell);
    vec2 line = 1.0 - clamp(abs(fract(cell - 0.5) - 0.5) / max(width, 1e-4), 0.0, 1.0);
    float on_line = max(line.x, line.y) * clamp(1.5 - max(width.x, width.y) * 3.0, 0.0, 1.0);
    vec4 colour = mix(u_floor, u_line, on_line * u_line.a);
    float fade = smoothstep(0.35 * u_extent, u_extent, length(v_ground - u_centre.xy));
    frag = vec4(mix(colour.rgb, u_background.rgb, fade), 1.0);
}
"""


def _compile(vertex: str, fragment: str) -> int:
    program = GL.glCreateProgram()
    for source, kind in ((vertex, GL.GL_VERTEX_SHADER), (fragment, GL.GL_FRAGMENT_SHADER)):
        shader = GL.glCreateShader(kind)
        GL.glShaderSource(shader, source)
        GL.glCompileShader(shader)
        if not GL.glGetShaderiv(shader, GL.GL_COMPILE_STATUS):
            raise RuntimeError(f"shader does not compile: {GL.glGetShaderInfoLog(shader).decode()}")
        GL.glAttachShader(program, shader)
        GL.glDeleteShader(shader)
    GL.glLinkProgram(program)
    if not GL.glGetProgramiv(program, GL.GL_LINK_STATUS):
        raise RuntimeError(f"shader program does not link: {GL.glGetProgramInfoLog(program).decode()}")
    return program


def capsule_mesh(rings: int, segments: int) -> tuple[np.ndarray, np.ndarray]:
    """A unit sphere cut at its equator: vertices (V, 4) (x, y, z on the sphere; w = 0 for the lower,
    start-cap half, 1 for the upper, end-cap half) and triangles (F, 3), counter-clockwise seen from
    outside; the band between the two equator rings becomes the capsule's cylinder. `rings` per
    half, `segments` around."""
    latitudes = np.concatenate([np.linspace(-np.pi / 2, 0, rings + 1), np.linspace(0, np.pi / 2, rings + 1)])
    ends = np.repeat([0.0, 1.0], rings + 1)
    longitude = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    lat, lon = latitudes[:, None], longitude[None, :]
    vertices = np.stack([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat) + 0 * lon,
                         ends[:, None] + 0 * lon], axis=-1).reshape(-1, 4)
    bands = len(latitudes) - 1
    ring, seg = np.meshgrid(np.arange(bands), np.arange(segments), indexing="ij")
    a = ring * segments + seg
    b = ring * segments + (seg + 1) % segments
    c, d = a + segments, b + segments
    lower, upper = np.stack([a, b, d], -1), np.stack([a, d, c], -1)
    # at the poles one of each pair has two vertices at the pole: leave it out
    faces = np.concatenate([lower[1:].reshape(-1, 3), upper[:-1].reshape(-1, 3)])
    return vertices.astype(np.float32), faces.astype(np.uint32)


DETAIL = {"fine": (3, 10), "coarse": (2, 8)}
"""Capsule meshes (rings per half, segments around): live views, and the small thumbnails (a
software renderer pays per triangle: 120 against 64)."""
QUAD = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=np.float32)  # counter-clockwise from above


class _Resources:
    """Programs and static buffers of one GL share group."""

    def __init__(self):
        self.capsule = _compile(CAPSULE_VS, CAPSULE_FS)
        self.shadow = _compile(SHADOW_VS, SHADOW_FS)
        self.ground = _compile(GROUND_VS, GROUND_FS)
        self.meshes = {}
        for detail, (rings, segments) in DETAIL.items():
            vertices, faces = capsule_mesh(rings, segments)
            self.meshes[detail] = (_buffer(GL.GL_ARRAY_BUFFER, vertices),
                                   _buffer(GL.GL_ELEMENT_ARRAY_BUFFER, faces), faces.size)
        self.quad = _buffer(GL.GL_ARRAY_BUFFER, QUAD)


_RESOURCES: dict = {}


def resources() -> _Resources:
    """The programs and buffers of the current context's share group (made on first use)."""
    group = QOpenGLContext.currentContext().shareGroup()
    if group not in _RESOURCES:
        _RESOURCES[group] = _Resources()
    return _RESOURCES[group]


def _buffer(target, data: np.ndarray) -> int:
    buffer = GL.glGenBuffers(1)
    GL.glBindBuffer(target, buffer)
    GL.glBufferData(target, data.nbytes, data, GL.GL_STATIC_DRAW)
    GL.glBindBuffer(target, 0)
    return buffer


def _matrix(matrix) -> np.ndarray:
    return np.array(matrix.data(), dtype=np.float32)


def _instanced(buffer: int, layout: list[tuple[int, int, int]], stride: int) -> None:
    """Point attributes (location, size, float offset) at `buffer`, one element per instance."""
    GL.glBindBuffer(GL.GL_ARRAY_BUFFER, buffer)
    for location, size, offset in layout:
        GL.glEnableVertexAttribArray(location)
        GL.glVertexAttribPointer(location, size, GL.GL_FLOAT, False, stride, ctypes.c_void_p(4 * offset))
        GL.glVertexAttribDivisor(location, 1)


def _release(locations) -> None:
    for location in locations:
        GL.glVertexAttribDivisor(location, 0)
        GL.glDisableVertexAttribArray(location)
    GL.glBindBuffer(GL.GL_ARRAY_BUFFER, 0)


class BodyItem(GLGraphicsItem.GLGraphicsItem):
    """Capsules (`set_capsules`: starts, ends (N, 3) GL metres, radii (N, 2), colours (N, 4)) and their
    contact shadow (`set_shadow`: blobs (M, 4) x, y, radius, darkness). `alpha` < 1 draws a
    translucent ghost: a depth pass first, so that only its front surface shows."""

    def __init__(self, alpha: float = 1.0, lit: bool = True, detail: str = "fine"):
        super().__init__()
        self.alpha, self.lit, self.detail = alpha, lit, detail
        self.instances = np.zeros((0, 12), dtype=np.float32)
        self.blobs = np.zeros((0, 4), dtype=np.float32)
        self._buffers: tuple[int, int] | None = None
        self._dirty = True
        self.setDepthValue(10 if alpha < 1 else 0)  # translucent after the opaque ones

    def set_capsules(self, starts, ends, radii, colors) -> None:
        count = len(starts)
        if self.instances.shape[0] != count:
            self.instances = np.zeros((count, 12), dtype=np.float32)
        data = self.instances
        data[:, 0:3], data[:, 3:6], data[:, 6:8], data[:, 8:12] = starts, ends, radii, colors
        self._changed()

    def set_shadow(self, blobs: np.ndarray) -> None:
        self.blobs = np.ascontiguousarray(blobs, dtype=np.float32)
        self._changed()

    def _changed(self) -> None:
        self._dirty = True
        self.update()

    def paint(self) -> None:
        if not len(self.instances):
            return
        gl = resources()
        if self._buffers is None:
            self._buffers = tuple(int(b) for b in GL.glGenBuffers(2))
        if self._dirty:
            for buffer, data in zip(self._buffers, (self.instances, self.blobs)):
                GL.glBindBuffer(GL.GL_ARRAY_BUFFER, buffer)
                GL.glBufferData(GL.GL_ARRAY_BUFFER, max(data.nbytes, 16), data if data.size else None,
                                GL.GL_DYNAMIC_DRAW)
            self._dirty = False
        mvp = _matrix(self.mvpMatrix())
        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glEnable(GL.GL_BLEND)
        # blend the colour, keep the target's alpha: an image of the scene stays opaque
        GL.glBlendFuncSeparate(GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA, GL.GL_ZERO, GL.GL_ONE)
        if len(self.blobs):
            self._paint_shadow(gl, mvp)
        GL.glUseProgram(gl.capsule)
        GL.glUniformMatrix4fv(GL.glGetUniformLocation(gl.capsule, "u_mvp"), 1, False, mvp)
        GL.glUniformMatrix4fv(GL.glGetUniformLocation(gl.capsule, "u_modelview"), 1, False,
                              _matrix(self.modelViewMatrix()))
        GL.glUniform1f(GL.glGetUniformLocation(gl.capsule, "u_alpha"), self.alpha)
        GL.glUniform1i(GL.glGetUniformLocation(gl.capsule, "u_lit"), int(self.lit))
        mesh, faces, count = gl.meshes[self.detail]
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, mesh)
        GL.glEnableVertexAttribArray(0)
        GL.glVertexAttribPointer(0, 4, GL.GL_FLOAT, False, 16, None)
        _instanced(self._buffers[0], [(1, 3, 0), (2, 3, 3), (3, 2, 6), (4, 4, 8)], 48)
        GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, faces)
        GL.glEnable(GL.GL_CULL_FACE)  # the far side of each capsule: half the triangles
        GL.glDepthMask(True)
        passes = [False, True] if self.alpha < 1 else [True]  # a ghost: depth only, then the nearest surface
        for colour in passes:
            GL.glColorMask(colour, colour, colour, colour)
            if colour and len(passes) == 2:
                GL.glDepthFunc(GL.GL_LEQUAL)
                GL.glDepthMask(False)
            GL.glDrawElementsInstanced(GL.GL_TRIANGLES, count, GL.GL_UNSIGNED_INT, None, len(self.instances))
        GL.glDisable(GL.GL_CULL_FACE)
        GL.glDepthFunc(GL.GL_LESS)
        GL.glDepthMask(True)
        GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, 0)
        _release([1, 2, 3, 4])
        GL.glDisableVertexAttribArray(0)
        GL.glUseProgram(0)

    def _paint_shadow(self, gl: _Resources, mvp: np.ndarray) -> None:
        GL.glUseProgram(gl.shadow)
        GL.glUniformMatrix4fv(GL.glGetUniformLocation(gl.shadow, "u_mvp"), 1, False, mvp)
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, gl.quad)
        GL.glEnableVertexAttribArray(0)
        GL.glVertexAttribPointer(0, 2, GL.GL_FLOAT, False, 8, None)
        _instanced(self._buffers[1], [(1, 4, 0)], 16)
        GL.glDepthMask(False)
        GL.glDrawArraysInstanced(GL.GL_TRIANGLE_FAN, 0, 4, len(self.blobs))
        GL.glDepthMask(True)
        _release([1])
        GL.glDisableVertexAttribArray(0)


class GroundItem(GLGraphicsItem.GLGraphicsItem):
    """The floor under the view's centre with grid lines every `spacing` metres, fading into the
    background at `extent` metres; drawn first (depth value -100)."""

    def __init__(self, floor=(0.19, 0.20, 0.235, 1.0), line=(0.30, 0.32, 0.37, 0.8), spacing: float = 0.5,
                 extent: float = 9.0):
        super().__init__()
        self.floor, self.line, self.spacing, self.extent = floor, line, spacing, extent
        self.setDepthValue(-100)

    def paint(self) -> None:
        gl, view = resources(), self.view()
        program = gl.ground
        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glDisable(GL.GL_BLEND)
        GL.glUseProgram(program)
        GL.glUniformMatrix4fv(GL.glGetUniformLocation(program, "u_mvp"), 1, False, _matrix(self.mvpMatrix()))
        centre = view.opts["center"]
        GL.glUniform3f(GL.glGetUniformLocation(program, "u_centre"), centre.x(), centre.y(), 0.0)
        GL.glUniform1f(GL.glGetUniformLocation(program, "u_extent"), self.extent)
        GL.glUniform1f(GL.glGetUniformLocation(program, "u_spacing"), self.spacing)
        GL.glUniform4f(GL.glGetUniformLocation(program, "u_floor"), *self.floor)
        GL.glUniform4f(GL.glGetUniformLocation(program, "u_line"), *self.line)
        GL.glUniform4f(GL.glGetUniformLocation(program, "u_background"), *view.opts["bgcolor"])
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, gl.quad)
        GL.glEnableVertexAttribArray(0)
        GL.glVertexAttribPointer(0, 2, GL.GL_FLOAT, False, 8, None)
        GL.glDrawArrays(GL.GL_TRIANGLE_FAN, 0, 4)
        GL.glDisableVertexAttribArray(0)
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, 0)
        GL.glUseProgram(0)

"""GLSL programs of the aquarium (GLSL 3.30 core) and compiling/linking them."""

from __future__ import annotations

from collections.abc import Iterable

from OpenGL import GL as gl

_LIGHTING = """
#version 330 core
// Lighting, caustics and fog are evaluated per vertex (Gouraud): on software OpenGL the
// fragment stage dominates, and the meshes are dense enough for smooth results.
uniform mat4 u_view_projection;
uniform vec3 u_eye;
uniform vec3 u_light_dir;
uniform vec3 u_key;
uniform vec3 u_ambient;
uniform vec3 u_fog;
uniform float u_fog_density;
uniform float u_fog_start;
uniform float u_water_y;
uniform float u_time;  // seconds modulo render.scenery.SCENERY_PERIOD (20 pi)
uniform float u_caustics;
uniform float u_specular;
out vec3 v_colour;
void shade(vec3 pos, vec3 normal, vec3 albedo) {
    vec3 n = normalize(normal);
    vec3 to_eye = normalize(u_eye - pos);
    if (dot(n, to_eye) < 0.0) n = -n;              // two-sided: fins, plant blades
    float depth = clamp((u_water_y - pos.y) / max(u_water_y, 1e-3), 0.0, 1.0);
    vec3 key = u_key * mix(1.0, 0.55, depth);       // light fades with water depth
    float diffuse = max(dot(n, u_light_dir), 0.0) * 0.85 + 0.15;
    vec3 h = normalize(u_light_dir + to_eye);
    float spec = pow(max(dot(n, h), 0.0), 32.0) * u_specular;
    float caustic = 0.0;
    if (u_caustics > 0.0) {
        float c = sin(pos.x * 47.0 + u_time * 1.3 + sin(pos.z * 31.0 + u_time * 0.6))
                * sin(pos.z * 43.0 - u_time * 1.1 + sin(pos.x * 29.0));
        caustic = pow(max(c, 0.0), 4.0) * u_caustics * max(n.y, 0.0);
    }
    vec3 colour = albedo * (u_ambient + key * diffuse) + key * (spec + caustic);
    float dist = max(length(u_eye - pos) - u_fog_start, 0.0);
    float fog = 1.0 - exp(-u_fog_density * dist);
    v_colour = mix(colour, u_fog, clamp(fog, 0.0, 0.85));
    gl_Position = u_view_projection * vec4(pos, 1.0);
}
"""

LIT_VERTEX = (
    _LIGHTING
    + """
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_colour;
void main() { shade(a_pos, a_normal, a_colour); }
"""
)

# The plant blades sway here, from their rest pose (render.scenery.PlantField): the same
# motion as PlantField.at, so a frame uploads no plant geometry, only the time.
PLANT_VERTEX = (
    _LIGHTING
    + """
layout(location = 0) in vec3 a_pos;     // the blade at zero sway
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_colour;
layout(location = 3) in vec3 a_sway;    // bend, lift, phase
void main() {
    float s = 0.09 * sin(0.9 * u_time + a_sway.z) + 0.03 * sin(2.3 * u_time + 2.0 * a_sway.z);
    shade(a_pos + vec3(a_sway.x * s, -a_sway.y * abs(s), 0.5 * a_sway.x * s), a_normal, a_colour);
}
"""
)

LIT_FRAGMENT = """
#version 330 core
in vec3 v_colour;
uniform float u_alpha;
out vec4 frag;
void main() { frag = vec4(v_colour, u_alpha); }
"""

LINE_VERTEX = """
#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 2) in vec4 a_colour;
uniform mat4 u_view_projection;
out vec4 v_colour;
void main() {
    v_colour = a_colour;
    gl_Position = u_view_projection * vec4(a_pos, 1.0);
}
"""

LINE_FRAGMENT = """
#version 330 core
in vec4 v_colour;
out vec4 frag;
void main() { frag = v_colour; }
"""

BACKGROUND_VERTEX = """
#version 330 core
out vec2 v_uv;
void main() {
    vec2 p = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
    v_uv = p * 0.5 + 0.5;
    gl_Position = vec4(p, 0.9999, 1.0);
}
"""

BACKGROUND_FRAGMENT = """
#version 330 core
in vec2 v_uv;
uniform vec3 u_top;
uniform vec3 u_bottom;
out vec4 frag;
void main() { frag = vec4(mix(u_bottom, u_top, smoothstep(0.0, 1.0, v_uv.y)), 1.0); }
"""


class ShaderError(RuntimeError):
    """A shader failed to compile or link (message includes the driver log)."""


def _compile(source: str, kind: int) -> int:
    shader = gl.glCreateShader(kind)
    gl.glShaderSource(shader, source)
    gl.glCompileShader(shader)
    if not gl.glGetShaderiv(shader, gl.GL_COMPILE_STATUS):
        log = gl.glGetShaderInfoLog(shader)
        raise ShaderError(f"shader compile failed: {log!r}")
    return int(shader)


class Program:
    """A linked program with cached uniform locations and values.

    A uniform keeps its value in the program object, so a ``set_*`` with the value it
    already holds makes no GL call: a frame whose camera and light did not change sets
    only the time. (Each GL call hands the GIL to the simulation thread and waits to get
    it back, see ``btstudio.ui.aquarium.sim_loop``.)
    """

    def __init__(self, vertex: str, fragment: str) -> None:
        vs, fs = _compile(vertex, gl.GL_VERTEX_SHADER), _compile(fragment, gl.GL_FRAGMENT_SHADER)
        self.id = int(gl.glCreateProgram())
        gl.glAttachShader(self.id, vs)
        gl.glAttachShader(self.id, fs)
        gl.glLinkProgram(self.id)
        if not gl.glGetProgramiv(self.id, gl.GL_LINK_STATUS):
            raise ShaderError(f"program link failed: {gl.glGetProgramInfoLog(self.id)!r}")
        gl.glDeleteShader(vs)
        gl.glDeleteShader(fs)
        self._locations: dict[str, int] = {}
        self._values: dict[str, object] = {}

    def _changed(self, name: str, value: object) -> bool:
        if self._values.get(name) == value:
            return False
        self._values[name] = value
        return True

    def use(self) -> None:
        gl.glUseProgram(self.id)

    def location(self, name: str) -> int:
        if name not in self._locations:
            self._locations[name] = int(gl.glGetUniformLocation(self.id, name))
        return self._locations[name]

    def set_matrix(self, name: str, matrix: object) -> None:
        import numpy as np

        values = np.asarray(matrix, np.float32).tolist()  # a sequence: typed in every PyOpenGL
        if self._changed(name, values):
            gl.glUniformMatrix4fv(self.location(name), 1, gl.GL_TRUE, values)

    def set_vec3(self, name: str, value: Iterable[float]) -> None:
        x, y, z = (float(v) for v in value)
        if self._changed(name, (x, y, z)):
            gl.glUniform3f(self.location(name), x, y, z)

    def set_float(self, name: str, value: float) -> None:
        if self._changed(name, float(value)):
            gl.glUniform1f(self.location(name), float(value))

    def delete(self) -> None:
        gl.glDeleteProgram(self.id)

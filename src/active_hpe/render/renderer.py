"""An offscreen RGB-D renderer of the world and of dynamic meshes (the person) on CPU.

OpenGL 3.3 through moderngl on a headless EGL context (Mesa llvmpipe here, any GPU driver elsewhere):
diffuse + ambient shading, a directional sun with a shadow map, a checker ground and a sky gradient.
Depth is metric and exact (optical z written to a float target, not read from the depth buffer), and
a mask tells which dynamic mesh each pixel shows.
"""

import functools
import os
from dataclasses import dataclass

import numpy as np

from ..world import World
from . import geometry, shaders
from .projection import (invert_transform, optical_projection, spheres_in_view, sun_clip_from_world,
                         validate_pose)

MAX_MASK_ID = 255


def _color(value, name):
    c = np.asarray(value, dtype=np.float64)
    if c.shape != (3,) or not np.all((c >= 0) & (c <= 1)):
        raise ValueError(f"{name} must be three numbers in [0, 1], got {value}")
    return c


@dataclass
class Lighting:
    light_direction: tuple = (0.45, 0.3, -0.85)   # direction the sunlight travels in world (need not be unit)
    sun_color: tuple = (0.72, 0.70, 0.64)
    ambient_color: tuple = (0.36, 0.38, 0.42)

    def validate(self):
        d = np.asarray(self.light_direction, dtype=np.float64)
        if d.shape != (3,) or not np.all(np.isfinite(d)) or np.linalg.norm(d) < 1e-9:
            raise ValueError(f"Lighting.light_direction must be a non-zero 3-vector, got {self.light_direction}")
        _color(self.sun_color, "Lighting.sun_color")
        _color(self.ambient_color, "Lighting.ambient_color")

    def unit_direction(self):
        d = np.asarray(self.light_direction, dtype=np.float64)
        return d / np.linalg.norm(d)


@dataclass
class Background:
    zenith_color: tuple = (0.35, 0.55, 0.85)
    horizon_color: tuple = (0.75, 0.83, 0.92)
    ground_color_a: tuple = (0.33, 0.45, 0.22)   # the two squares of the ground checker
    ground_color_b: tuple = (0.40, 0.52, 0.27)
    checker_size: float = 1.0                      # m

    def validate(self):
        for name in ("zenith_color", "horizon_color", "ground_color_a", "ground_color_b"):
            _color(getattr(self, name), f"Background.{name}")
        if not self.checker_size > 0:
            raise ValueError(f"Background.checker_size must be > 0, got {self.checker_size}")


@dataclass
class RenderResult:
    color: np.ndarray   # (H, W, 3) uint8 RGB
    depth: np.ndarray   # (H, W) float32, metres along optical z, 0 = no return (sky, beyond far)
    mask: np.ndarray    # (H, W) uint8, the mask_id of the dynamic mesh seen, 0 = scene


@dataclass
class _GpuMesh:
    vbo: object
    ibo: object
    scene_vao: object
    shadow_vao: object
    positions: np.ndarray   # kept on the CPU to fit shadow maps and to cull
    index_count: int
    mask_id: int = 0
    # How front faces wind on screen ('ccw' / 'cw') when the mesh is closed, so back faces can be
    # culled (half the triangles on a rasteriser that pays per triangle); None: drawn two-sided.
    front_face: object = None
    normals: object = None    # geometry.VertexNormals of a dynamic mesh (its faces tell an unchanged topology)

    @property
    def vertex_count(self):
        return len(self.positions)

    def bounding_sphere(self):
        low, high = self.positions.min(axis=0), self.positions.max(axis=0)
        return 0.5 * (low + high), 0.5 * float(np.linalg.norm(high - low))

    def release(self):
        for resource in (self.scene_vao, self.shadow_vao, self.vbo, self.ibo):
            resource.release()


@dataclass(frozen=True)
class _Draw:
    """A contiguous range of a mesh's index buffer."""
    mesh: _GpuMesh
    first: int
    count: int


def _draw_all(mesh):
    return _Draw(mesh, 0, mesh.index_count)


@dataclass
class _Programs:
    scene: object
    sky: object
    shadow: object


class _ShadowMap:
    """A depth texture seen from the sun, fitted around a set of casters."""

    def __init__(self, ctx, program, size, margin):
        import moderngl

        self.texture = ctx.depth_texture((size, size))
        self.texture.compare_func = "<="
        self.texture.filter = (moderngl.LINEAR, moderngl.LINEAR)   # bilinear percentage-closer filtering
        self.texture.repeat_x = self.texture.repeat_y = False
        self.frame = ctx.framebuffer(depth_attachment=self.texture)
        self.program = program
        self.margin = margin
        self.valid = False
        self.clip_from_world = np.eye(4)
        self.normal_offset = 0.0

    def render(self, ctx, draws, light_direction):
        import moderngl

        draws = [draw for draw in draws if draw.count]
        self.valid = bool(draws)
        if not self.valid:
            return
        points = np.vstack([draw.mesh.positions for draw in draws])
        self.clip_from_world = sun_clip_from_world(light_direction, points, self.margin)
        # 1.5 texels (in metres across the light) along the normal: enough to clear acne.
        across = 2.0 / np.linalg.norm(self.clip_from_world[0, :3])   # metres spanned by the map
        self.normal_offset = 1.5 * across / self.texture.width
        self.frame.use()
        self.frame.clear(depth=1.0)
        ctx.enable(moderngl.DEPTH_TEST)
        _write_matrix(self.program["sun_clip_from_world"], self.clip_from_world)
        for draw in draws:
            # The sun's view keeps the winding (its x, y axes are right-handed seen from the sun).
            _set_culling(ctx, draw.mesh.front_face, mirrored=False)
            draw.mesh.shadow_vao.render(moderngl.TRIANGLES, vertices=draw.count, first=draw.first)

    def bind(self, scene_program, prefix, location):
        scene_program[f"{prefix}_shadows"].value = self.valid
        scene_program[f"{prefix}_shadow_map"].value = location
        _write_matrix(scene_program[f"{prefix}_sun_clip_from_world"], self.clip_from_world)
        scene_program[f"{prefix}_normal_offset"].value = self.normal_offset
        self.texture.use(location=location)

    def release(self):
        self.frame.release()
        self.texture.release()


_MIRRORED = {"ccw": "cw", "cw": "ccw"}


def _set_culling(ctx, front_face, mirrored):
    """Culls back faces of a mesh whose front faces wind `front_face` in the world (None: two-sided);
    mirrored: the projection flips the image (the camera's does, see projection.py)."""
    import moderngl

    if front_face is None:
        ctx.disable(moderngl.CULL_FACE)
    else:
        ctx.front_face = _MIRRORED[front_face] if mirrored else front_face
        ctx.cull_face = "back"
        ctx.enable(moderngl.CULL_FACE)


def _create_context():
    import moderngl  # imported here so that importing active_hpe.render never needs a GL stack

    # No display server: Mesa's EGL must not try X11/Wayland even when DISPLAY is set (rviz under xvfb).
    os.environ.setdefault("EGL_PLATFORM", "surfaceless")
    return moderngl.create_standalone_context(backend="egl")


def _in_own_context(method):
    """Makes the renderer's GL context current for the call: several Renderers may live in one
    thread, and GL calls go to whichever context is current."""
    @functools.wraps(method)
    def wrapper(self, *args, **kwargs):
        with self._ctx:
            return method(self, *args, **kwargs)
    return wrapper


def _write_matrix(uniform, matrix):
    uniform.write(np.asarray(matrix, dtype=np.float32).T.tobytes())   # GLSL is column-major


def _merge_ranges(first, count):
    """Contiguous (first, count) index ranges merged into as few as possible."""
    order = np.argsort(first)
    first, count = first[order], count[order]
    end = first + count
    breaks = np.flatnonzero(first[1:] != end[:-1]) + 1
    starts = np.concatenate([[0], breaks])
    stops = np.concatenate([breaks, [len(first)]]) - 1
    return list(zip(first[starts].tolist(), (end[stops] - first[starts]).tolist()))


class Renderer:
    """Renders colour, metric depth and a mesh mask from a pinhole camera's optical frame.

    The static scene (World) is uploaded once with levels of detail; each frame draws only the objects
    in view, each at the coarsest level whose geometric error is below lod_tolerance x its distance
    (0 = always the finest). Dynamic meshes (set_mesh) may change every frame.
    One Renderer owns one GL context and must be used from the thread that created it.
    """

    def __init__(self, camera, near=0.05, far=100.0, light_direction=Lighting.light_direction, shadows=True,
                 static_shadow_map_size=4096, dynamic_shadow_map_size=1024, cylinder_segments=64,
                 sphere_subdivisions=2, lod_tolerance=1e-3):
        if not 0 < near < far or not np.isfinite(far):
            raise ValueError(f"Renderer: need 0 < near < far < inf, got near={near}, far={far}")
        for name, size in (("static_shadow_map_size", static_shadow_map_size),
                           ("dynamic_shadow_map_size", dynamic_shadow_map_size)):
            if not 64 <= size <= 8192:
                raise ValueError(f"Renderer.{name} must be in [64, 8192], got {size}")
        if not cylinder_segments >= 6:
            raise ValueError(f"Renderer.cylinder_segments must be >= 6, got {cylinder_segments}")
        if not 0 <= sphere_subdivisions <= 5:
            raise ValueError(f"Renderer.sphere_subdivisions must be in [0, 5], got {sphere_subdivisions}")
        if not 0 <= lod_tolerance < 0.1:
            raise ValueError(f"Renderer.lod_tolerance must be in [0, 0.1), got {lod_tolerance}")
        self.camera = camera
        self.near, self.far = float(near), float(far)
        self._shadows = bool(shadows)
        self.cylinder_segments = int(cylinder_segments)
        self.sphere_subdivisions = int(sphere_subdivisions)
        self.lod_tolerance = float(lod_tolerance)
        self.lighting = Lighting(light_direction=tuple(light_direction))
        self.lighting.validate()
        self.background = Background()

        self._ctx = _create_context()
        self._programs = _Programs(
            scene=self._ctx.program(vertex_shader=shaders.SCENE_VERTEX, fragment_shader=shaders.SCENE_FRAGMENT),
            sky=self._ctx.program(vertex_shader=shaders.SKY_VERTEX, fragment_shader=shaders.SKY_FRAGMENT),
            shadow=self._ctx.program(vertex_shader=shaders.SHADOW_VERTEX, fragment_shader=shaders.SHADOW_FRAGMENT))
        size = (camera.width, camera.height)
        self._frame = self._ctx.framebuffer(
            color_attachments=[self._ctx.renderbuffer(size, 4), self._ctx.renderbuffer(size, 1, dtype="f4")],
            depth_attachment=self._ctx.depth_renderbuffer(size))
        self._static_shadow = _ShadowMap(self._ctx, self._programs.shadow, static_shadow_map_size, margin=0.5)
        self._dynamic_shadow = _ShadowMap(self._ctx, self._programs.shadow, dynamic_shadow_map_size, margin=0.1)
        corners = self._ctx.buffer(np.array([[-1, -1], [3, -1], [-1, 3]], dtype=np.float32).tobytes())
        self._sky_vao = self._ctx.vertex_array(self._programs.sky, [(corners, "2f", "in_corner")])
        self._ground = self._upload(geometry.ground_quad((0.0, 0.0), self.far))
        self._static_scene = None
        self._static = None
        self.set_static_scene(World())
        self._dynamic = {}

    # ---- scene content -------------------------------------------------------------------------

    @property
    def shadows(self):
        return self._shadows

    @shadows.setter
    @_in_own_context
    def shadows(self, enabled):
        self._shadows = bool(enabled)
        self._update_static_shadow()

    @_in_own_context
    def set_static_scene(self, world):
        """Uploads the trunks and canopies of an active_hpe.world.World (replacing the previous one)."""
        if self._static is not None:
            self._static.release()
        self._static_scene = geometry.world_scene(world, self.cylinder_segments, self.sphere_subdivisions)
        self._ground_z = world.ground.z
        self._static = self._upload(self._static_scene.mesh)
        self._static.front_face = "ccw"   # closed primitives, wound counter-clockwise outwards
        self._update_static_shadow()

    @_in_own_context
    def set_mesh(self, name, vertices, faces, colors, mask_id):
        """Adds or updates a dynamic mesh in world coordinates.

        vertices (N, 3), faces (M, 3) vertex indices, colors (N, 3) in [0, 1] per vertex, mask_id in
        1..255 (the value its pixels get in RenderResult.mask). Normals are computed here.
        """
        vertices = np.asarray(vertices, dtype=np.float32)
        faces = np.asarray(faces, dtype=np.int32)
        colors = np.asarray(colors, dtype=np.float32)
        if vertices.ndim != 2 or vertices.shape[1] != 3 or not np.all(np.isfinite(vertices)):
            raise ValueError(f"set_mesh({name!r}): vertices must be finite (N, 3), got shape {vertices.shape}")
        if faces.ndim != 2 or faces.shape[1] != 3 or len(faces) == 0:
            raise ValueError(f"set_mesh({name!r}): faces must be (M, 3) with M > 0, got shape {faces.shape}")
        if faces.min() < 0 or faces.max() >= len(vertices):
            raise ValueError(f"set_mesh({name!r}): face indices must be in [0, {len(vertices)})")
        if colors.shape != vertices.shape or not np.all((colors >= 0) & (colors <= 1)):
            raise ValueError(f"set_mesh({name!r}): colors must be (N, 3) in [0, 1], got shape {colors.shape}")
        if not (isinstance(mask_id, (int, np.integer)) and 1 <= mask_id <= MAX_MASK_ID):
            raise ValueError(f"set_mesh({name!r}): mask_id must be an integer in 1..{MAX_MASK_ID}, got {mask_id}")
        current = self._dynamic.get(name)
        same_topology = current is not None and current.vertex_count == len(vertices) and \
            np.array_equal(current.normals.faces, faces)
        if same_topology:   # the usual case of a posed body: only the vertices move
            current.vbo.write(geometry.Mesh(vertices, current.normals(vertices), colors, faces).interleaved().tobytes())
            current.positions = vertices
        else:
            if current is not None:
                current.release()
            normals = geometry.VertexNormals(faces.copy(), len(vertices))
            current = self._upload(geometry.Mesh(vertices, normals(vertices), colors, faces))
            current.normals = normals
            # Posing does not change whether a mesh is closed nor how it winds: checked once per topology.
            current.front_face = geometry.closed_mesh_winding(vertices, faces)
            self._dynamic[name] = current
        current.mask_id = int(mask_id)

    @_in_own_context
    def remove_mesh(self, name):
        """Removes a dynamic mesh; unknown names are ignored."""
        mesh = self._dynamic.pop(name, None)
        if mesh is not None:
            mesh.release()

    def set_background(self, background):
        """Sky and ground appearance (a Background)."""
        background.validate()
        self.background = background

    @_in_own_context
    def set_lighting(self, lighting):
        """Sun direction and colours (a Lighting)."""
        lighting.validate()
        self.lighting = lighting
        self._update_static_shadow()

    # ---- rendering -----------------------------------------------------------------------------

    @_in_own_context
    def render(self, T_world_camera):
        """Renders from the camera whose OPTICAL frame has pose T_world_camera (4x4) in world."""
        T_world_camera = validate_pose(T_world_camera)
        camera_from_world = invert_transform(T_world_camera)
        clip_from_world = optical_projection(self.camera, self.near, self.far) @ camera_from_world
        # The ground is unbounded: a square of it as large as the far plane follows the camera.
        ground = geometry.ground_quad(T_world_camera[:2, 3], self.far, self._ground_z)
        self._ground.vbo.write(ground.interleaved().tobytes())
        casters = [_draw_all(m) for m in self._dynamic.values()] if self.shadows else []
        self._dynamic_shadow.render(self._ctx, casters, self.lighting.unit_direction())
        # The ground goes last: where objects stand in front of it, the depth test rejects its
        # fragments before they are shaded.
        draws = (self._static_draws(camera_from_world) + self._dynamic_draws(camera_from_world)
                 + [_draw_all(self._ground)])
        self._render_view(T_world_camera, camera_from_world, clip_from_world, draws)
        return self._read_back()

    def release(self):
        """Frees the GL context and everything in it."""
        self._ctx.release()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.release()

    # ---- internals -----------------------------------------------------------------------------

    def _upload(self, mesh):
        # Buffers of zero size are not allowed: an empty mesh keeps one dummy vertex and no faces.
        vertex_data = mesh.interleaved() if len(mesh.positions) else np.zeros((1, 9), np.float32)
        face_data = mesh.faces if len(mesh.faces) else np.zeros((1, 3), np.int32)
        vbo = self._ctx.buffer(vertex_data.tobytes())
        ibo = self._ctx.buffer(face_data.astype(np.int32).tobytes())
        scene_vao = self._ctx.vertex_array(self._programs.scene, [(vbo, "3f 3f 3f", "in_position", "in_normal",
                                                                   "in_color")], index_buffer=ibo, index_element_size=4)
        shadow_vao = self._ctx.vertex_array(self._programs.shadow, [(vbo, "3f 24x", "in_position")],
                                            index_buffer=ibo, index_element_size=4)
        positions = np.asarray(mesh.positions) if len(mesh.positions) else np.zeros((1, 3), np.float32)
        return _GpuMesh(vbo, ibo, scene_vao, shadow_vao, positions, int(mesh.faces.size))

    def _update_static_shadow(self):
        # Static casters never move: their shadow map is rendered once, at the finest level.
        scene = self._static_scene
        draws = [_Draw(self._static, 0, int(scene.index_count[:, 0].sum()))] if self.shadows else []
        self._static_shadow.render(self._ctx, draws, self.lighting.unit_direction())

    def _static_draws(self, camera_from_world):
        scene = self._static_scene
        if scene.object_count == 0:
            return []
        centres = scene.centres @ camera_from_world[:3, :3].T + camera_from_world[:3, 3]
        visible = np.flatnonzero(spheres_in_view(self.camera, self.near, self.far, centres, scene.radii))
        if len(visible) == 0:
            return []
        distance = np.maximum(np.linalg.norm(centres[visible], axis=1) - scene.radii[visible], self.near)
        # errors are non-decreasing with the level: count the coarser levels that are good enough.
        level = np.sum(scene.errors[visible, 1:] <= self.lod_tolerance * distance[:, None], axis=1)
        ranges = _merge_ranges(scene.first_index[visible, level], scene.index_count[visible, level])
        return [_Draw(self._static, first, count) for first, count in ranges]

    def _dynamic_draws(self, camera_from_world):
        draws = []
        for mesh in self._dynamic.values():
            centre, radius = mesh.bounding_sphere()
            centre_camera = camera_from_world[:3, :3] @ centre + camera_from_world[:3, 3]
            if spheres_in_view(self.camera, self.near, self.far, centre_camera, [radius])[0]:
                draws.append(_draw_all(mesh))
        return draws

    def _render_view(self, T_world_camera, camera_from_world, clip_from_world, draws):
        import moderngl

        camera, lighting, background = self.camera, self.lighting, self.background
        self._frame.use()
        self._frame.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)

        scene = self._programs.scene
        _write_matrix(scene["clip_from_world"], clip_from_world)
        _write_matrix(scene["camera_from_world"], camera_from_world)
        scene["camera_position"].value = tuple(T_world_camera[:3, 3])
        scene["to_sun"].value = tuple(-lighting.unit_direction())
        scene["sun_color"].value = tuple(lighting.sun_color)
        scene["ambient_color"].value = tuple(lighting.ambient_color)
        scene["checker_a"].value = tuple(background.ground_color_a)
        scene["checker_b"].value = tuple(background.ground_color_b)
        scene["checker_size"].value = float(background.checker_size)
        self._static_shadow.bind(scene, "static", location=0)
        self._dynamic_shadow.bind(scene, "dynamic", location=1)
        self._ctx.enable(moderngl.DEPTH_TEST)
        self._ctx.depth_func = "<"
        # State changes only when it differs from the previous draw's.
        state = None
        for draw in draws:
            if (draw.mesh.front_face, draw.mesh is self._ground, draw.mesh.mask_id) != state:
                state = (draw.mesh.front_face, draw.mesh is self._ground, draw.mesh.mask_id)
                _set_culling(self._ctx, state[0], mirrored=True)
                scene["checker"].value, scene["mask_id"].value = state[1], float(state[2])
            draw.mesh.scene_vao.render(moderngl.TRIANGLES, vertices=draw.count, first=draw.first)

        # The sky last, at the far end of the depth range: only the pixels nothing covered are shaded.
        sky = self._programs.sky
        sky["world_from_camera_rotation"].write(np.asarray(T_world_camera[:3, :3], np.float32).T.tobytes())
        sky["intrinsics"].value = (camera.fx, camera.fy, camera.cx, camera.cy)
        sky["zenith_color"].value = tuple(background.zenith_color)
        sky["horizon_color"].value = tuple(background.horizon_color)
        sky["haze_color"].value = tuple(0.5 * (np.asarray(background.ground_color_a) + background.horizon_color))
        self._ctx.disable(moderngl.CULL_FACE)
        self._ctx.depth_func = "<="
        self._sky_vao.render(moderngl.TRIANGLES)

    def _read_back(self):
        # Rows come out top first (see projection.py); the mask rides in the colour's alpha.
        h, w = self.camera.height, self.camera.width
        rgba = np.frombuffer(self._frame.read(components=4, attachment=0), np.uint8).reshape(h, w, 4)
        depth = np.frombuffer(self._frame.read(components=1, attachment=1, dtype="f4"), np.float32).reshape(h, w)
        return RenderResult(color=np.ascontiguousarray(rgba[:, :, :3]), depth=depth.copy(), mask=rgba[:, :, 3].copy())

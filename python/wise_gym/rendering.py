"""A side view of a WiSE craft over the water, drawn with pygame (independent of Gymnasium).

:class:`Renderer` draws the craft of a craft file — the stepped hull with its keel line, the wing
section, the high T-tail with the elevator at its deflection, the engine pylon — at its true pitch
and height over the calm water, with a height scale in metres (left) and in wing chords (right), a
trail of the recent path of its CG (and a small map of the last seconds of it), and a readout of
speed, height, pitch, throttle, elevator, the hydrodynamic regime C_v and the last reward.

    renderer = Renderer("wise18")            # render_mode="rgb_array" by default
    renderer.reset(state)                    # state: x, h, u, w, theta, q, throttle, elevator
    renderer.record(state, reward=0.1, t=0.05)
    frame = renderer.render()                # (400, 600, 3) uint8

With ``render_mode="human"`` the frame is shown in a window instead and :meth:`Renderer.render`
waits for the clock of ``fps`` frames per second. Without a display (no ``DISPLAY`` nor
``WAYLAND_DISPLAY`` on Linux) SDL's ``dummy`` video driver is used, unless ``SDL_VIDEODRIVER`` is set.
"""

from __future__ import annotations

import math
import os
import sys
from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10: tomli if installed, else wise18's geometry constants
    try:
        import tomli as tomllib  # type: ignore[no-redef]
    except ModuleNotFoundError:
        tomllib = None  # type: ignore[assignment]

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
import pygame  # noqa: E402  (after hiding pygame's greeting)

__all__ = ["CraftGeometry", "Renderer", "RENDER_MODES", "craft_file", "hydro_regime"]

RENDER_MODES = ("human", "rgb_array")
G = 9.81

#: The preset craft files of the core (in the source tree).
CRAFT_DIR = Path(__file__).resolve().parents[2] / "crates/wise-core/craft"


def craft_file(craft: str | os.PathLike[str]) -> Path | None:
    """The TOML file of a craft: a path to a ``.toml`` file, or a preset name; ``None`` if not found."""
    path = Path(craft)
    if path.suffix == ".toml":
        return path if path.is_file() else None
    preset = CRAFT_DIR / f"{craft}.toml"
    return preset if preset.is_file() else None


@dataclass(frozen=True)
class CraftGeometry:
    """What the picture needs of a craft file, in body axes (x forward of the CG, z down, metres).

    The defaults are those of ``crates/wise-core/craft/wise18.toml``.
    """

    name: str = "wise18"
    mass_kg: float = 7200.0
    chord: float = 5.87
    span: float = 15.0
    wing_ac_x: float = 0.5
    wing_ac_z: float = -0.3
    wing_incidence_deg: float = 2.0
    wing_te_x: float = -3.9
    wing_te_z: float = -0.3
    tail_area: float = 30.0
    tail_aspect_ratio: float = 4.0
    tail_x: float = -10.0
    tail_z: float = -3.5
    tail_incidence_deg: float = -2.0
    beam: float = 2.0
    deadrise_deg: float = 18.0
    step_x: float = -0.6
    step_keel_z: float = 1.0
    forebody_length: float = 8.0
    bottom_angle_deg: float = 7.0
    bow_taper_length: float = 3.0
    afterbody_length: float = 6.0
    step_height: float = 0.15
    afterbody_keel_angle_deg: float = 6.0
    depth: float = 2.2
    thrust_z: float = -1.5
    elevator_min_deg: float = -25.0
    elevator_max_deg: float = 20.0

    @classmethod
    def load(cls, craft: str | os.PathLike[str] = "wise18") -> CraftGeometry:
        """From a craft preset name or ``.toml`` path; wise18's values when the file is not found."""
        path = craft_file(craft)
        if path is None or tomllib is None:
            return cls()
        return cls.from_toml(path)

    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> CraftGeometry:
        with open(path, "rb") as f:
            doc = tomllib.load(f)
        d = cls()
        wing, tail, hull = doc.get("wing", {}), doc.get("tail", {}), doc.get("hull", {})
        prop, act, mass = doc.get("propulsion", {}), doc.get("actuators", {}), doc.get("mass", {})
        chord = float(wing.get("chord_m", d.chord))
        ac_x = float(wing.get("ac_x_m", d.wing_ac_x))
        return cls(
            name=str(doc.get("name", Path(path).stem)),
            mass_kg=float(mass.get("mass_kg", d.mass_kg)),
            chord=chord,
            span=float(wing.get("span_m", d.span)),
            wing_ac_x=ac_x,
            wing_ac_z=float(wing.get("ac_z_m", d.wing_ac_z)),
            wing_incidence_deg=float(wing.get("incidence_deg", d.wing_incidence_deg)),
            wing_te_x=float(wing.get("ge_ref_x_m", ac_x - 0.75 * chord)),
            wing_te_z=float(wing.get("ge_ref_z_m", wing.get("ac_z_m", d.wing_te_z))),
            tail_area=float(tail.get("area_m2", d.tail_area)),
            tail_aspect_ratio=float(tail.get("aspect_ratio", d.tail_aspect_ratio)),
            tail_x=float(tail.get("x_m", d.tail_x)),
            tail_z=float(tail.get("z_m", d.tail_z)),
            tail_incidence_deg=float(tail.get("incidence_deg", d.tail_incidence_deg)),
            beam=float(hull.get("beam_m", d.beam)),
            deadrise_deg=float(hull.get("deadrise_deg", d.deadrise_deg)),
            step_x=float(hull.get("step_x_m", d.step_x)),
            step_keel_z=float(hull.get("step_keel_z_m", d.step_keel_z)),
            forebody_length=float(hull.get("forebody_length_m", d.forebody_length)),
            bottom_angle_deg=float(hull.get("bottom_angle_deg", d.bottom_angle_deg)),
            bow_taper_length=float(hull.get("bow_taper_length_m", d.bow_taper_length)),
            afterbody_length=float(hull.get("afterbody_length_m", d.afterbody_length)),
            step_height=float(hull.get("step_height_m", d.step_height)),
            afterbody_keel_angle_deg=float(hull.get("afterbody_keel_angle_deg", d.afterbody_keel_angle_deg)),
            depth=float(hull.get("depth_m", d.depth)),
            thrust_z=float(prop.get("thrust_z_m", d.thrust_z)),
            elevator_min_deg=float(act.get("elevator_min_deg", d.elevator_min_deg)),
            elevator_max_deg=float(act.get("elevator_max_deg", d.elevator_max_deg)),
        )

    # -- derived hull stations ---------------------------------------------------------------------
    @property
    def bow_x(self) -> float:
        return self.step_x + self.forebody_length

    @property
    def stern_x(self) -> float:
        return self.step_x - self.afterbody_length

    @property
    def deck_z(self) -> float:
        return self.step_keel_z - self.depth

    @property
    def tail_chord(self) -> float:
        return math.sqrt(self.tail_area / self.tail_aspect_ratio)

    def keel_corners(self) -> list[tuple[float, float]]:
        """Bow, step (forebody and afterbody side) and stern on the keel line, as in the core."""
        bow_z = self.step_keel_z - self.forebody_length * math.tan(math.radians(self.bottom_angle_deg))
        aft_z = self.step_keel_z - self.step_height
        stern_z = aft_z - self.afterbody_length * math.tan(math.radians(self.afterbody_keel_angle_deg))
        return [
            (self.bow_x, bow_z),
            (self.step_x, self.step_keel_z),
            (self.step_x, aft_z),
            (self.stern_x, stern_z),
        ]

    def hull_clearance(self, h: float, theta: float) -> float:
        """Height of the lowest hull point above the calm water, m (negative: in the water)."""
        s, c = math.sin(theta), math.cos(theta)
        return min(h + x * s - z * c for x, z in self.keel_corners())

    def wing_height_over_chord(self, h: float, theta: float) -> float:
        """Height of the wing's trailing edge over the chord (the observation's h/c)."""
        s, c = math.sin(theta), math.cos(theta)
        return (h + self.wing_te_x * s - self.wing_te_z * c) / self.chord

    def cv(self, u: float, w: float, theta: float) -> float:
        """Speed coefficient C_v = V / sqrt(g b) of the ground speed V = dx/dt = u cos(theta) + w sin(theta)
        (forward only), as the core's hydrodynamics use it."""
        ground_speed = u * math.cos(theta) + w * math.sin(theta)
        return max(ground_speed, 0.0) / math.sqrt(G * self.beam)


def hydro_regime(cv: float, clearance: float, hydro: str = "planing") -> str:
    """The regime of the hull: airborne (clear of the water); on the water, for the planing method,
    transitional (C_v < 2.5), blending (2.5-3.5, the model's blend into Savitsky) or planing; for the
    hydrostatic method (buoyancy only) always "hydrostatic"."""
    if clearance > 0.0:
        return "airborne"
    if hydro == "hydrostatic":
        return "hydrostatic"
    if cv < 2.5:
        return "transitional"
    if cv < 3.5:
        return "blending"
    return "planing"


# -- colours ----------------------------------------------------------------------------------------
SKY_TOP = (170, 205, 235)
SKY_BOTTOM = (228, 240, 250)
WATER = (28, 92, 150, 125)
WATER_LINE = (16, 58, 104)
HULL = (246, 246, 242)
OUTLINE = (40, 44, 52)
KEEL = (196, 40, 32)
WING = (84, 96, 112)
TAIL = (120, 132, 148)
ELEVATOR = (238, 150, 20)
CANOPY = (70, 110, 150)
TRAIL = (214, 84, 30)
TEXT = (20, 24, 30)
PANEL = (255, 255, 255, 190)
TARGET = (30, 140, 60)


def _airfoil(n: int, thickness: float, camber: float) -> np.ndarray:
    """(2n - 1, 2) points (s along the chord from the leading edge, y up), NACA 4-digit shape."""
    s = 0.5 * (1.0 - np.cos(np.linspace(0.0, math.pi, n)))
    yt = 5 * thickness * (0.2969 * np.sqrt(s) - 0.1260 * s - 0.3516 * s**2 + 0.2843 * s**3 - 0.1015 * s**4)
    p = 0.4
    yc = np.where(
        s < p, camber / p**2 * (2 * p * s - s**2), camber / (1 - p) ** 2 * (1 - 2 * p + 2 * p * s - s**2)
    )
    upper = np.column_stack([s, yc + yt])
    lower = np.column_stack([s, yc - yt])[::-1][1:]
    return np.vstack([upper, lower])


class Renderer:
    """Side view of one craft, as an RGB array or in a window.

    Args:
        craft: a craft preset name or a craft ``.toml`` path (its geometry is read with ``tomllib``;
            wise18's geometry if the file cannot be found), or a :class:`CraftGeometry`.
        render_mode: ``"rgb_array"`` (default) or ``"human"``.
        width, height: frame size in pixels (default 600 x 400).
        fps: frames per second of the ``"human"`` window (the control rate, 20).
        trail_seconds: length of the recorded path, s.
        control_dt: time between recorded states, s (sizes the trail buffer).
        title: the window caption.
        hydro: the hydrodynamic method, ``"planing"`` or ``"hydrostatic"`` (names the regime).
    """

    metadata = {"render_modes": list(RENDER_MODES)}

    def __init__(
        self,
        craft: str | os.PathLike[str] | CraftGeometry = "wise18",
        render_mode: str = "rgb_array",
        width: int = 600,
        height: int = 400,
        fps: float = 20.0,
        trail_seconds: float = 15.0,
        control_dt: float = 0.05,
        title: str | None = None,
        hydro: str = "planing",
    ) -> None:
        if render_mode not in RENDER_MODES:
            raise ValueError(f"render_mode: {render_mode!r} is not one of {list(RENDER_MODES)}")
        self.geometry = craft if isinstance(craft, CraftGeometry) else CraftGeometry.load(craft)
        self.render_mode = render_mode
        self.width, self.height = int(width), int(height)
        self.fps = float(fps)
        self.hydro = hydro
        self.control_dt = float(control_dt)
        self.title = title or f"wise-gym: {self.geometry.name}"
        self.trail: deque[tuple[float, float]] = deque(maxlen=max(2, round(trail_seconds / control_dt)))
        self.state: np.ndarray | None = None
        self.reward: float | None = None
        self.t: float | None = None
        self.target_height: float | None = None
        # Layout: metres to pixels, the water line's row at zero pan, the CG's column.
        self.scale = 22.0 * self.height / 400.0
        self.water_y = 0.75 * self.height
        self.cg_x = 0.5 * self.width + 2.3 * self.scale
        self._surface: Any = None
        self._overlay: Any = None
        self._sky: Any = None
        self._fonts: dict[int, Any] = {}
        self._window: Any = None
        self._clock: Any = None
        self._shapes = self._build_shapes()

    # -- state -------------------------------------------------------------------------------------
    def reset(self, state: np.ndarray, *, t: float | None = 0.0, target_height: float | None = None) -> None:
        """Start a new episode at ``state``: clears the trail and the last reward."""
        self.trail.clear()
        self.reward = None
        self.record(state, t=t, target_height=target_height)

    def record(
        self,
        state: np.ndarray,
        *,
        reward: float | None = None,
        t: float | None = None,
        target_height: float | None = None,
    ) -> None:
        """Remember the craft's state (8,) after a step, and add its CG to the trail."""
        s = np.array(state, dtype=np.float64).reshape(8)
        self.state = s
        self.reward = None if reward is None else float(reward)
        self.t = None if t is None else float(t)
        if target_height is not None:
            self.target_height = float(target_height)
        if np.isfinite(s[:2]).all():
            self.trail.append((float(s[0]), float(s[1])))

    # -- output ------------------------------------------------------------------------------------
    def render(self) -> np.ndarray | None:
        """The frame of the last recorded state: an (H, W, 3) uint8 array, or ``None`` in "human" mode
        (the frame is shown in the window, at most ``fps`` times a second)."""
        surface = self.draw()
        if self.render_mode == "human":
            self._show(surface)
            return None
        return np.ascontiguousarray(
            np.transpose(np.array(pygame.surfarray.pixels3d(surface)), axes=(1, 0, 2))
        )

    def frame(self, state: np.ndarray, **readout: Any) -> np.ndarray:
        """The RGB frame of ``state`` (keeps the trail; ``readout``: reward, t, target_height)."""
        self.record(state, **readout)
        surface = self.draw()
        return np.ascontiguousarray(
            np.transpose(np.array(pygame.surfarray.pixels3d(surface)), axes=(1, 0, 2))
        )

    def close(self) -> None:
        """Close the window (if it is still this renderer's)."""
        if self._window is not None:
            if pygame.display.get_init() and pygame.display.get_surface() is self._window:
                pygame.display.quit()
            self._window = None
            self._clock = None

    def _show(self, surface: Any) -> None:
        if (
            self._window is None
            or not pygame.display.get_init()
            or pygame.display.get_surface() is not self._window
        ):
            if sys.platform.startswith("linux") and not (
                os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
            ):
                os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
            pygame.display.init()
            pygame.display.set_caption(self.title)
            self._window = pygame.display.set_mode((self.width, self.height))
            self._clock = pygame.time.Clock()
        self._window.blit(surface, (0, 0))
        pygame.event.pump()
        self._clock.tick(self.fps)
        pygame.display.flip()

    # -- drawing -----------------------------------------------------------------------------------
    def _font(self, size: int) -> Any:
        font = self._fonts.get(size)
        if font is None:
            if not pygame.font.get_init():
                pygame.font.init()
            font = self._fonts[size] = pygame.font.Font(None, size)
        return font

    def _text(self, text: str, pos: tuple[float, float], size: int = 18, color=TEXT, anchor: str = "topleft"):
        img = self._font(size).render(text, True, color)
        rect = img.get_rect(**{anchor: (round(pos[0]), round(pos[1]))})
        self._surface.blit(img, rect)
        return rect

    def _build_shapes(self) -> dict[str, np.ndarray]:
        """The craft's outlines in body axes (x forward, z down), built once."""
        g = self.geometry
        bow, step, step_aft, stern = g.keel_corners()
        deck = g.deck_z
        # Hull: keel line with its step, transom, deck, a rounded bow.
        bow_len = min(2.5, 0.4 * g.forebody_length)
        phi = np.linspace(0.0, 0.5 * math.pi, 12)
        bow_curve = np.column_stack(
            [g.bow_x - bow_len + bow_len * np.sin(phi), bow[1] - (bow[1] - deck) * np.cos(phi)]
        )
        hull = np.vstack([[step, step_aft, stern, (g.stern_x, deck)], bow_curve, [bow]])
        keel = np.array([bow, step, step_aft, stern])
        # Chine of the vee forebody (the beam tapers to the bow).
        xs = np.linspace(g.step_x, g.bow_x - 0.3, 12)
        taper0 = g.bow_x - g.bow_taper_length
        r = np.clip((xs - taper0) / max(g.bow_taper_length, 1e-6), 0.0, 1.0)
        half_beam = 0.5 * g.beam * np.sqrt(np.maximum(1.0 - r * r, 0.0))
        keel_z = g.step_keel_z - (xs - g.step_x) * math.tan(math.radians(g.bottom_angle_deg))
        chine = np.column_stack([xs, keel_z - half_beam * math.tan(math.radians(g.deadrise_deg))])
        # Cabin on the forward deck.
        x0 = g.step_x + 0.25 * g.forebody_length
        x1 = g.bow_x - bow_len
        cabin = np.array([(x1, deck), (x1 - 0.8, deck - 0.6), (x0 + 0.6, deck - 0.65), (x0, deck)])
        # Wing section (cambered, 12 %) at its incidence through its quarter chord.
        shapes = {
            "hull": hull,
            "keel": keel,
            "chine": chine,
            "cabin": cabin,
            "wing": self._section(g.wing_ac_x, g.wing_ac_z, g.chord, g.wing_incidence_deg, 0.12, 0.04),
        }
        # Fin: swept, from the afterbody deck up to the tailplane.
        ct = g.tail_chord
        tail_le = g.tail_x + 0.25 * ct
        base_front = g.stern_x + min(2.0, 0.35 * g.afterbody_length)
        shapes["fin"] = np.array(
            [
                (base_front, deck),
                (tail_le - 0.2, g.tail_z + 0.05),
                (tail_le - 0.6 * ct, g.tail_z + 0.05),
                (g.stern_x + 0.2, deck + 0.05),
            ]
        )
        # Engine nacelle on a pylon at the thrust line, propeller disc in front of it.
        zt = g.thrust_z
        nx0, nx1 = g.wing_ac_x - 1.2, g.wing_ac_x + 1.5
        shapes["pylon"] = np.array([(nx0 + 0.6, deck), (nx0 + 0.9, zt), (nx1 - 0.9, zt), (nx1 - 0.4, deck)])
        shapes["nacelle"] = np.array(
            [(nx1, zt - 0.05), (nx1 - 0.3, zt - 0.3), (nx0, zt - 0.2), (nx0, zt + 0.2), (nx1 - 0.3, zt + 0.3)]
        )
        shapes["propeller"] = np.array([(nx1 + 0.05, zt - 1.2), (nx1 + 0.05, zt + 1.2)])
        return shapes

    def _section(self, ac_x: float, ac_z: float, chord: float, incidence_deg: float, t: float, m: float):
        """An aerofoil section in body axes, through its quarter chord (ac_x, ac_z)."""
        i = math.radians(incidence_deg)
        d = np.array([-math.cos(i), math.sin(i)])  # leading edge to trailing edge
        n = np.array([-math.sin(i), -math.cos(i)])  # "up" (towards -z)
        le = np.array([ac_x, ac_z]) - 0.25 * chord * d
        pts = _airfoil(16, t, m) * chord
        return le + pts[:, :1] * d + pts[:, 1:] * n

    def _tail_and_elevator(self, elevator_rad: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Tailplane (fixed part), elevator (35 % of the chord, deflected; + = trailing edge down)
        and the neutral elevator chord, in body axes."""
        g = self.geometry
        ct = g.tail_chord
        i = math.radians(g.tail_incidence_deg)
        d = np.array([-math.cos(i), math.sin(i)])
        n = np.array([-math.sin(i), -math.cos(i)])
        le = np.array([g.tail_x, g.tail_z]) - 0.25 * ct * d
        pts = _airfoil(16, 0.10, 0.0)
        hinge = 0.65
        fixed = pts[pts[:, 0] <= hinge + 1e-9]
        flap = pts[pts[:, 0] >= hinge - 1e-9]
        cd, sd = math.cos(elevator_rad), math.sin(elevator_rad)
        a = flap[:, 0] - hinge
        y = flap[:, 1]
        flap = np.column_stack([hinge + a * cd + y * sd, -a * sd + y * cd])

        def body(p: np.ndarray) -> np.ndarray:
            return le + (p[:, :1] * ct) * d + (p[:, 1:] * ct) * n

        neutral = np.array([[hinge, 0.0], [1.0, 0.0]])
        return body(fixed), body(flap), body(neutral)

    def draw(self) -> Any:
        """Draw the last recorded state onto the frame surface and return it (a ``pygame.Surface``)."""
        if not pygame.font.get_init():
            pygame.font.init()
        w, h = self.width, self.height
        if self._surface is None:
            self._surface = pygame.Surface((w, h))
            self._overlay = pygame.Surface((w, h), pygame.SRCALPHA)
            self._sky = pygame.Surface((w, h))
            for row in range(h):
                f = row / max(h - 1, 1)
                color = [round(a + (b - a) * f) for a, b in zip(SKY_TOP, SKY_BOTTOM, strict=True)]
                pygame.draw.line(self._sky, color, (0, row), (w, row))
        surf = self._surface
        surf.blit(self._sky, (0, 0))
        state = self.state if self.state is not None else np.zeros(8)
        x, hgt, u, wv, theta, _q, throttle, elevator = (float(v) for v in state)
        finite = bool(np.isfinite(state).all())
        if not finite:
            x, hgt, theta = (v if math.isfinite(v) else 0.0 for v in (x, hgt, theta))
        s = self.scale
        cam_h = max(0.0, hgt - 5.0)
        water_y = self.water_y + cam_h * s

        def screen(points_x: np.ndarray, points_h: np.ndarray) -> list[tuple[float, float]]:
            px = self.cg_x + (points_x - x) * s
            py = self.water_y - (points_h - cam_h) * s
            return list(zip(px.tolist(), py.tolist(), strict=True))

        st, ct = math.sin(theta), math.cos(theta)

        def body(points: np.ndarray) -> list[tuple[float, float]]:
            xb, zb = points[:, 0], points[:, 1]
            return screen(x + xb * ct + zb * st, hgt + xb * st - zb * ct)

        # Distance posts every 10 m (labels every 50 m) and ripples, fixed to the water.
        left = x - (self.cg_x / s) - 10.0
        right = x + (w - self.cg_x) / s + 10.0
        for post in np.arange(math.floor(left / 10.0) * 10.0, right, 10.0):
            (px, top), (_, bottom) = screen(np.array([post, post]), np.array([1.0, -0.4]))
            pygame.draw.line(surf, (120, 120, 120), (px, top), (px, bottom), 2)
            pygame.draw.circle(surf, (230, 80, 40), (round(px), round(top)), 3)
        # Target height.
        if self.target_height is not None and math.isfinite(self.target_height):
            ty = self.water_y - (self.target_height - cam_h) * s
            for x0 in range(48, w - 60, 14):
                pygame.draw.line(surf, TARGET, (x0, ty), (x0 + 7, ty), 1)
            self._text(f"target {self.target_height:.2f} m", (w - 62, ty - 2), 15, TARGET, "bottomright")
        # Trail of the CG.
        if len(self.trail) >= 2:
            pts = np.array(self.trail)
            keep = pts[:, 0] > left
            if keep.sum() >= 2:
                pygame.draw.lines(surf, TRAIL, False, screen(pts[keep, 0], pts[keep, 1]), 2)
        # The craft.
        if finite:
            shapes = self._shapes
            tail, flap, neutral = self._tail_and_elevator(elevator)
            pygame.draw.polygon(surf, TAIL, body(shapes["fin"]))
            pygame.draw.polygon(surf, OUTLINE, body(shapes["fin"]), 1)
            pygame.draw.polygon(surf, TAIL, body(shapes["pylon"]))
            pygame.draw.polygon(surf, HULL, body(shapes["hull"]))
            pygame.draw.polygon(surf, OUTLINE, body(shapes["hull"]), 1)
            pygame.draw.polygon(surf, CANOPY, body(shapes["cabin"]))
            pygame.draw.lines(surf, (150, 150, 150), False, body(shapes["chine"]), 1)
            pygame.draw.lines(surf, KEEL, False, body(shapes["keel"]), 3)
            pygame.draw.polygon(surf, WING, body(shapes["wing"]))
            pygame.draw.polygon(surf, OUTLINE, body(shapes["wing"]), 1)
            pygame.draw.polygon(surf, WING, body(shapes["nacelle"]))
            pygame.draw.line(surf, (90, 90, 90), *body(shapes["propeller"]), 2)
            pygame.draw.polygon(surf, TAIL, body(tail))
            pygame.draw.polygon(surf, OUTLINE, body(tail), 1)
            pygame.draw.line(surf, (150, 150, 150), *body(neutral), 1)
            pygame.draw.polygon(surf, ELEVATOR, body(flap))
            pygame.draw.polygon(surf, OUTLINE, body(flap), 1)
            cg = body(np.array([[0.0, 0.0]]))[0]
            pygame.draw.circle(surf, OUTLINE, (round(cg[0]), round(cg[1])), 4)
            pygame.draw.circle(surf, HULL, (round(cg[0]), round(cg[1])), 2)
        # Water over the immersed hull.
        overlay = self._overlay
        overlay.fill((0, 0, 0, 0))
        if water_y < h:
            pygame.draw.rect(overlay, WATER, pygame.Rect(0, round(water_y), w, h))
        surf.blit(overlay, (0, 0))
        if water_y < h:
            pygame.draw.line(surf, WATER_LINE, (0, water_y), (w, water_y), 2)
            for rip in np.arange(math.floor(left / 2.5) * 2.5, right, 2.5):
                for depth, off in ((0.5, 0.0), (1.3, 1.25), (2.4, 0.6)):
                    (px, py), (qx, _) = screen(
                        np.array([rip + off, rip + off + 0.8]), np.array([-depth, -depth])
                    )
                    if py < h:
                        pygame.draw.line(surf, (120, 170, 215), (px, py), (qx, py), 1)
            for post in np.arange(math.ceil(left / 50.0) * 50.0, right, 50.0):
                ((px, py),) = screen(np.array([post]), np.array([-0.3]))
                if py < h - 10:
                    self._text(f"{post:.0f} m", (px, py), 15, (235, 240, 250), "midtop")
        self._draw_scales(cam_h, hgt, theta, finite)
        self._draw_readout(x, hgt, u, wv, theta, throttle, elevator, finite)
        self._draw_map()
        return surf

    def _draw_scales(self, cam_h: float, hgt: float, theta: float, finite: bool) -> None:
        """Height scales: metres on the left, wing chords on the right (0 = calm water)."""
        surf, s, w, h = self._surface, self.scale, self.width, self.height
        top_h = cam_h + (self.water_y - 124.0 * h / 400.0) / s
        bottom_h = cam_h - (h - self.water_y) / s
        lx, rx = 40, w - 46

        def row(height: float) -> float:
            return self.water_y - (height - cam_h) * s

        y_top, y_bottom = row(top_h), row(max(bottom_h, cam_h - 1.0 if cam_h > 0 else 0.0))
        pygame.draw.line(surf, TEXT, (lx, y_top), (lx, y_bottom), 1)
        pygame.draw.line(surf, TEXT, (rx, y_top), (rx, y_bottom), 1)
        for m in range(math.ceil(max(bottom_h, 0.0 if cam_h == 0 else bottom_h)), math.floor(top_h) + 1):
            y = row(m)
            pygame.draw.line(surf, TEXT, (lx - 5, y), (lx, y), 1)
            self._text(f"{m}", (lx - 7, y), 15, TEXT, "midright")
        self._text("h, m", (lx - 4, y_top - 8), 15, TEXT, "bottomleft")
        chord = self.geometry.chord
        k0 = math.ceil(max(bottom_h, 0.0 if cam_h == 0 else bottom_h) / (0.25 * chord))
        for k in range(k0, math.floor(top_h / (0.25 * chord)) + 1):
            y = row(0.25 * k * chord)
            pygame.draw.line(surf, TEXT, (rx, y), (rx + 5, y), 1)
            self._text(f"{0.25 * k:g}", (rx + 7, y), 15, TEXT, "midleft")
        self._text("h/c", (rx + 4, y_top - 8), 15, TEXT, "bottomright")
        if finite:
            y = row(hgt)
            pygame.draw.polygon(surf, TRAIL, [(lx + 1, y), (lx + 8, y - 4), (lx + 8, y + 4)])
            hc = self.geometry.wing_height_over_chord(hgt, theta)
            y = row(hc * chord)
            pygame.draw.polygon(surf, WING, [(rx - 1, y), (rx - 8, y - 4), (rx - 8, y + 4)])

    def _draw_readout(self, x, hgt, u, wv, theta, throttle, elevator, finite: bool) -> None:
        g = self.geometry
        panel = pygame.Surface((300, 92), pygame.SRCALPHA)
        panel.fill(PANEL)
        self._surface.blit(panel, (6, 6))
        if not finite:
            self._text("non-finite state (craft held)", (12, 10), 20, KEEL)
            return
        speed = math.hypot(u, wv)
        cv = g.cv(u, wv, theta)
        clearance = g.hull_clearance(hgt, theta)
        hc = g.wing_height_over_chord(hgt, theta)
        t = "" if self.t is None else f"t {self.t:6.2f} s    "
        reward = "-" if self.reward is None else f"{self.reward:+.4f}"
        lines = [
            f"{t}x {x:7.1f} m",
            f"speed {speed:5.1f} m/s   C_v {cv:4.2f}  {hydro_regime(cv, clearance, self.hydro)}",
            f"height {hgt:5.2f} m   h/c {hc:4.2f}   hull {clearance:+.2f} m",
            f"pitch {math.degrees(theta):+5.1f} deg   elevator {math.degrees(elevator):+5.1f} deg",
            f"throttle {throttle:4.2f}   reward {reward}",
        ]
        for k, line in enumerate(lines):
            self._text(line, (12, 10 + 17 * k), 18)
        # Throttle and elevator gauges.
        bx, by = 214, 78
        pygame.draw.rect(self._surface, OUTLINE, pygame.Rect(bx, by, 86, 8), 1)
        pygame.draw.rect(
            self._surface, TRAIL, pygame.Rect(bx + 1, by + 1, round(84 * min(max(throttle, 0.0), 1.0)), 6)
        )
        lo, hi = g.elevator_min_deg, g.elevator_max_deg
        span = hi - lo
        zero = bx + 86 * (-lo / span)
        e = min(max(math.degrees(elevator), lo), hi)
        pos = bx + 86 * (e - lo) / span
        pygame.draw.line(self._surface, OUTLINE, (bx, by - 10), (bx + 86, by - 10), 1)
        pygame.draw.line(self._surface, OUTLINE, (zero, by - 14), (zero, by - 6), 1)
        pygame.draw.circle(self._surface, ELEVATOR, (round(pos), by - 10), 4)

    def _draw_map(self) -> None:
        """The recorded path, h against x, in a small map at the top right."""
        if len(self.trail) < 2:
            return
        w = self.width
        mw, mh = 190, 70
        x0, y0 = w - mw - 8, 8
        panel = pygame.Surface((mw, mh), pygame.SRCALPHA)
        panel.fill(PANEL)
        self._surface.blit(panel, (x0, y0))
        pts = np.array(self.trail)
        xs, hs = pts[:, 0], pts[:, 1]
        xmin, xmax = float(xs.min()), float(xs.max())
        if xmax - xmin < 20.0:
            xmin = xmax - 20.0
        hmax = max(3.0, float(hs.max()) + 0.5)
        hmin = min(-0.5, float(hs.min()))
        inner = (x0 + 6, y0 + 16, mw - 12, mh - 22)

        def to_map(xv, hv):
            px = inner[0] + (xv - xmin) / (xmax - xmin) * inner[2]
            py = inner[1] + inner[3] - (hv - hmin) / (hmax - hmin) * inner[3]
            return px, py

        wl = to_map(np.array([xmin, xmax]), np.array([0.0, 0.0]))
        pygame.draw.line(self._surface, WATER_LINE, (wl[0][0], wl[1][0]), (wl[0][1], wl[1][1]), 1)
        px, py = to_map(xs, hs)
        pygame.draw.lines(self._surface, TRAIL, False, list(zip(px.tolist(), py.tolist(), strict=True)), 1)
        pygame.draw.circle(self._surface, OUTLINE, (round(px[-1]), round(py[-1])), 3)
        seconds = (len(self.trail) - 1) * self.control_dt
        self._text(f"path, last {seconds:.0f} s: {xs[-1] - xs[0]:.0f} m", (x0 + 6, y0 + 3), 15)

// Camera feature: presets (front / side / top / follow), the paper's arrow-key view rotation, and
// the orbit as numbers. Attribute `camera` (a preset, or `orbit:<azimuthDeg>,<elevationDeg>,
// <distance>,<tx>,<ty>,<tz>` as in share links; the older name `camera-preset` is an alias); event
// `camerachange` (preset chosen, transition or user orbit finished).

import { type CameraPreset, isCameraPreset, type Orbit, type Stage } from '../../render/index.ts';
import type { PlayerConstructor, SinewPlayerBase } from '../player-base.ts';

export interface CameraApi {
  /** The preset last chosen, or null after the user orbited away (follow stays on while orbiting). */
  cameraPreset: CameraPreset | null;
  setCameraPreset(preset: CameraPreset, options?: { instant?: boolean }): void;
  /** Rotate the view about the subject by whole steps (15 degrees around, 10 degrees up/down). */
  rotateView(azimuthSteps: number, elevationSteps: number): void;
  cameraOrbit: Orbit | null;
  /** The `camera` attribute: a preset name or 'orbit:...' text; '' once the user orbited away. */
  camera: string;
}

/** `orbit:az,el,distance,tx,ty,tz` (degrees, metres) -> Orbit, or null when it is not one. */
export function parseOrbitText(text: string | null): Orbit | null {
  if (!text || !text.startsWith('orbit:')) return null;
  const n = text
    .slice(6)
    .split(',')
    .map((v) => (v.trim() === '' ? NaN : Number(v)));
  if (n.length !== 6 || !n.every(Number.isFinite)) return null;
  const [azimuthDeg, elevationDeg, distance, x, y, z] = n as [number, number, number, number, number, number];
  if (elevationDeg < -90 || elevationDeg > 90 || !(distance > 0)) return null;
  return { azimuthDeg, elevationDeg, distance, target: [x, y, z] };
}

// eslint-disable-next-line max-lines-per-function -- a mixin: the rule measures the class; its methods are held to the limit
export function CameraFeature<T extends PlayerConstructor<SinewPlayerBase>>(Base: T) {
  abstract class Camera extends Base implements CameraApi {
    static override get observedAttributes(): string[] {
      return [...super.observedAttributes, 'camera', 'camera-preset'];
    }

    /** Applied when the stage exists and something is loaded. */
    private pendingOrbit: Orbit | null = null;
    private framed = false;

    get cameraPreset(): CameraPreset | null {
      if (this.stage) return this.stage.rig.preset;
      const a = this.getAttribute('camera');
      return isCameraPreset(a) ? a : null;
    }

    set cameraPreset(preset: CameraPreset | null) {
      if (preset === null) this.removeAttribute('camera');
      else this.setCameraPreset(preset);
    }

    get camera(): string {
      return this.getAttribute('camera') ?? '';
    }

    set camera(value: string) {
      if (value) this.setAttribute('camera', value);
      else this.removeAttribute('camera');
    }

    setCameraPreset(preset: CameraPreset, options: { instant?: boolean } = {}): void {
      if (!isCameraPreset(preset))
        throw new TypeError(`Unknown camera preset '${String(preset)}' (front, side, top, follow)`);
      if (this.getAttribute('camera') !== preset) {
        this.setAttribute('camera', preset); // attributeChangedCallback applies it
        if (!options.instant) return;
      }
      this.applyPreset(preset, options.instant === true);
    }

    rotateView(azimuthSteps: number, elevationSteps: number): void {
      const stage = this.ensureStage();
      if (!stage) return;
      stage.rig.rotate(azimuthSteps, elevationSteps);
      // Like a drag, turning the view leaves a fixed preset (follow keeps following), so the
      // preset no longer claims a view it does not show (share links carry the orbit instead).
      if (stage.rig.preset !== null && stage.rig.preset !== 'follow') {
        stage.rig.preset = null;
        this.removeAttribute('camera');
        this.removeAttribute('camera-preset');
      }
      this.emitChange();
      this.requestRender();
    }

    get cameraOrbit(): Orbit | null {
      return this.stage ? this.stage.rig.getOrbit() : this.pendingOrbit;
    }

    set cameraOrbit(orbit: Orbit | null) {
      if (!orbit) return;
      this.removeAttribute('camera');
      if (!this.stage) {
        this.pendingOrbit = orbit;
        return;
      }
      this.stage.rig.setOrbit(orbit);
      this.requestRender();
    }

    override attributeChangedCallback(name: string, old: string | null, value: string | null): void {
      super.attributeChangedCallback(name, old, value);
      // The alias only forwards: `camera` is the one the element reads.
      if (name === 'camera-preset' && value !== null && value !== this.getAttribute('camera'))
        this.setAttribute('camera', value);
      if (name !== 'camera' || old === value) return;
      if (isCameraPreset(value)) this.applyPreset(value, false);
      else {
        const orbit = parseOrbitText(value);
        if (orbit && this.stage && this.playerFigures.length > 0) {
          this.stage.rig.setOrbit(orbit);
          this.emitChange();
          this.requestRender();
        } else if (orbit) this.pendingOrbit = orbit; // applied by frame() once there is a scene
      }
    }

    protected override stageCreated(stage: Stage): void {
      super.stageCreated(stage);
      stage.controls.addEventListener('end', () => {
        // After a drag the preset attribute no longer describes the view (follow excepted).
        if (stage.rig.preset === null && this.hasAttribute('camera')) this.removeAttribute('camera');
        if (stage.rig.preset === null) this.removeAttribute('camera-preset');
        this.emitChange();
      });
      this.frame(true);
    }

    protected override clipsLoaded(replaced: boolean): void {
      super.clipsLoaded(replaced);
      if (replaced) this.framed = false;
      this.frame(true);
    }

    /** First view of a new scene: the requested preset/orbit, else the three-quarter home view. */
    private frame(instant: boolean): void {
      const stage = this.stage;
      if (!stage || this.framed || this.playerFigures.length === 0) return;
      this.framed = true;
      const preset = this.getAttribute('camera');
      if (this.pendingOrbit) {
        stage.rig.setOrbit(this.pendingOrbit, instant);
        this.pendingOrbit = null;
      } else if (isCameraPreset(preset)) stage.rig.setPreset(preset, this.subject, instant);
      else stage.rig.setHome(this.subject, instant);
      this.requestRender();
    }

    private applyPreset(preset: CameraPreset, instant: boolean): void {
      const stage = this.stage;
      if (!stage || this.playerFigures.length === 0) return; // applied by frame() later
      stage.rig.setPreset(preset, this.subject, instant);
      this.emitChange();
      this.requestRender();
    }

    private emitChange(): void {
      this.dispatchEvent(new Event('camerachange', { bubbles: true, composed: true }));
    }
  }
  return Camera;
}

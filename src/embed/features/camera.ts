// Camera feature: presets (front / side / top / follow), the paper's arrow-key view rotation, and
// the orbit as numbers. Attribute `camera-preset`; event `camerachange` (preset chosen, transition
// or user orbit finished).

import { isCameraPreset, type CameraPreset, type Orbit, type Stage } from '../../render';
import type { PlayerConstructor, SinewPlayerBase } from '../player-base';

export interface CameraApi {
  /** The preset last chosen, or null after the user orbited away (follow stays on while orbiting). */
  cameraPreset: CameraPreset | null;
  setCameraPreset(preset: CameraPreset, options?: { instant?: boolean }): void;
  /** Rotate the view about the subject by whole steps (15 degrees around, 10 degrees up/down). */
  rotateView(azimuthSteps: number, elevationSteps: number): void;
  cameraOrbit: Orbit | null;
}

export function CameraFeature<T extends PlayerConstructor<SinewPlayerBase>>(Base: T) {
  abstract class Camera extends Base implements CameraApi {
    static override get observedAttributes(): string[] {
      return [...super.observedAttributes, 'camera-preset'];
    }

    /** Applied when the stage exists and something is loaded. */
    private pendingOrbit: Orbit | null = null;
    private framed = false;

    get cameraPreset(): CameraPreset | null {
      if (this.stage) return this.stage.rig.preset;
      const a = this.getAttribute('camera-preset');
      return isCameraPreset(a) ? a : null;
    }

    set cameraPreset(preset: CameraPreset | null) {
      if (preset === null) this.removeAttribute('camera-preset');
      else this.setCameraPreset(preset);
    }

    setCameraPreset(preset: CameraPreset, options: { instant?: boolean } = {}): void {
      if (!isCameraPreset(preset)) throw new TypeError(`Unknown camera preset '${preset}' (front, side, top, follow)`);
      if (this.getAttribute('camera-preset') !== preset) {
        this.setAttribute('camera-preset', preset); // attributeChangedCallback applies it
        if (!options.instant) return;
      }
      this.applyPreset(preset, options.instant === true);
    }

    rotateView(azimuthSteps: number, elevationSteps: number): void {
      const stage = this.ensureStage();
      if (!stage) return;
      stage.rig.rotate(azimuthSteps, elevationSteps);
      this.requestRender();
    }

    get cameraOrbit(): Orbit | null {
      return this.stage ? this.stage.rig.getOrbit() : this.pendingOrbit;
    }

    set cameraOrbit(orbit: Orbit | null) {
      if (!orbit) return;
      this.removeAttribute('camera-preset');
      if (!this.stage) {
        this.pendingOrbit = orbit;
        return;
      }
      this.stage.rig.setOrbit(orbit);
      this.requestRender();
    }

    override attributeChangedCallback(name: string, old: string | null, value: string | null): void {
      super.attributeChangedCallback(name, old, value);
      if (name === 'camera-preset' && old !== value && isCameraPreset(value)) this.applyPreset(value, false);
    }

    protected override stageCreated(stage: Stage): void {
      super.stageCreated(stage);
      stage.controls.addEventListener('end', () => {
        // After a drag the preset attribute no longer describes the view (follow excepted).
        if (stage.rig.preset === null && this.hasAttribute('camera-preset')) this.removeAttribute('camera-preset');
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
      const preset = this.getAttribute('camera-preset');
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

// The 3D stage: renderer, scene, lights, floor, camera and its controls. Figures are added by the
// player. Nothing here runs unless asked: the player calls update()/render() only when something
// changed (render on demand), so a paused player costs nothing.
//
// Units: metres, Y up (the ASF world frame scaled to metres).

import {
  ACESFilmicToneMapping,
  Color,
  DirectionalLight,
  Fog,
  HemisphereLight,
  PCFShadowMap,
  PerspectiveCamera,
  Scene,
  Vector3,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

import { CameraRig, type Subject } from './camera-rig.ts';
import type { FigureView } from './figure.ts';
import { Ground } from './ground.ts';
import { BACKGROUND } from './palette.ts';

export interface StageOptions {
  canvas: HTMLCanvasElement;
  /** Keep the drawing buffer after compositing (lets tests and recorders read any frame; slower). */
  preserveDrawingBuffer?: boolean;
}

/** Half-size (metres) of the area the shadow covers around the focus, at least. */
const SHADOW_HALF_EXTENT = 3;

export class Stage {
  readonly renderer: WebGLRenderer;
  readonly scene = new Scene();
  readonly camera = new PerspectiveCamera(38, 16 / 9, 0.05, 400);
  readonly controls: OrbitControls;
  readonly rig: CameraRig;
  readonly ground = new Ground();
  /** Front-side key light (no shadow: from the viewer's side its shadow would hide behind the figures). */
  private readonly keyLight = new DirectionalLight('#fff4e6', 2.0);
  /** Near-overhead light that casts the shadows, so they pool around the feet and read from any view. */
  private readonly topLight = new DirectionalLight('#ffffff', 0.9);
  private readonly rimLight = new DirectionalLight('#b8d4ff', 1.1);
  private readonly hemiLight = new HemisphereLight('#dde6f2', '#3a3430', 1.35);
  private readonly figures = new Set<FigureView>();
  /** Where the light and the grid fade are centred (metres). */
  private readonly focus = new Vector3();
  private poolRadius = 4.5;
  private readonly lightOffset = new Vector3(3.2, 4.5, 4.2);
  private readonly topOffset = new Vector3(0.8, 9, 0.6);
  private readonly rimOffset = new Vector3(-4, 3, -5);

  /**
   * Context loss (a GPU reset, or the browser's limit of about 16 live contexts reclaiming this one):
   * onContextLost runs when it happens; if the browser gives the context back, three.js rebuilds
   * its GL state and onContextRestored runs (the owner draws again: nothing else would). A context
   * the browser never restores stays lost: the owner replaces the stage (and its canvas).
   */
  onContextLost: (() => void) | null = null;
  onContextRestored: (() => void) | null = null;
  private lost = false;
  private readonly canvas: HTMLCanvasElement;

  constructor(options: StageOptions) {
    this.canvas = options.canvas;
    this.canvas.addEventListener('webglcontextlost', this.handleContextLost);
    this.canvas.addEventListener('webglcontextrestored', this.handleContextRestored);
    this.renderer = new WebGLRenderer({
      canvas: options.canvas,
      antialias: true,
      alpha: false,
      preserveDrawingBuffer: options.preserveDrawingBuffer ?? false,
      powerPreference: 'high-performance',
    });
    this.renderer.setClearColor(BACKGROUND, 1);
    this.renderer.toneMapping = ACESFilmicToneMapping;
    this.renderer.toneMappingExposure = 1.0;
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = PCFShadowMap;

    this.scene.background = new Color(BACKGROUND);
    this.scene.fog = new Fog(BACKGROUND, 14, 60);

    const shadow = this.topLight.shadow;
    shadow.mapSize.set(1024, 1024); // 6 mm texels over the default 6 m square: enough under a soft kernel
    shadow.radius = 4; // PCF kernel radius in texels: a soft edge, as under a large softbox
    shadow.bias = -0.0004;
    shadow.normalBias = 0.02;
    shadow.camera.near = 0.5;
    shadow.camera.far = 30;
    this.topLight.castShadow = true;
    this.scene.add(this.hemiLight, this.keyLight, this.keyLight.target, this.topLight, this.topLight.target);
    this.scene.add(this.rimLight, this.rimLight.target);
    this.scene.add(this.ground.object);

    this.camera.position.set(3.2, 1.9, 4.6);
    this.controls = new OrbitControls(this.camera, options.canvas);
    this.controls.target.set(0, 0.95, 0);
    this.controls.enableDamping = true;
    this.controls.dampingFactor = 0.12;
    this.controls.minDistance = 0.4;
    this.controls.maxDistance = 80;
    this.controls.maxPolarAngle = Math.PI * 0.49; // stay above the floor
    this.controls.zoomToCursor = true;
    this.controls.update();
    this.rig = new CameraRig(this.camera, this.controls);
    this.setFocus(this.focus, SHADOW_HALF_EXTENT);
  }

  addFigure(figure: FigureView): void {
    this.figures.add(figure);
    this.scene.add(figure.root);
  }

  removeFigure(figure: FigureView): void {
    this.figures.delete(figure);
    figure.root.removeFromParent();
  }

  setFloor(y: number): void {
    this.ground.setHeight(y);
    this.rig.setFloor(y);
  }

  /**
   * Centre the lights and the shadow on `center` covering at least `halfExtent` metres each way.
   * Called per frame while playing; allocation-free.
   */
  setFocus(center: Vector3, halfExtent: number): void {
    this.focus.copy(center);
    this.poolRadius = Math.max(3.5, halfExtent * 1.6);
    const e = Math.max(SHADOW_HALF_EXTENT, halfExtent);
    const cam = this.topLight.shadow.camera;
    if (cam.right !== e) {
      cam.left = -e;
      cam.right = e;
      cam.top = e;
      cam.bottom = -e;
      cam.updateProjectionMatrix();
    }
    this.ground.setShadowArea(center.x, center.z, e);
    this.keyLight.position.copy(center).add(this.lightOffset);
    this.keyLight.target.position.copy(center);
    this.topLight.position.copy(center).add(this.topOffset);
    this.topLight.target.position.copy(center);
    this.rimLight.position.copy(center).add(this.rimOffset);
    this.rimLight.target.position.copy(center);
  }

  /** Size in CSS pixels and the device pixel ratio to render at. */
  setSize(width: number, height: number, pixelRatio: number): void {
    this.renderer.setPixelRatio(pixelRatio);
    this.renderer.setSize(width, height, false);
    this.camera.aspect = width / Math.max(1, height);
    this.camera.updateProjectionMatrix();
  }

  /**
   * Advance camera motion by dt seconds (transitions, following, control damping).
   * Returns true while anything is still moving, so the caller schedules another frame.
   */
  update(dt: number, subject: Subject | null): boolean {
    const rigMoving = this.rig.update(dt, subject);
    // OrbitControls.update returns true while damping is still changing the camera.
    const controlsMoving = this.rig.animating ? false : this.controls.update(dt);
    const t = this.controls.target;
    this.ground.setCenter(t.x, t.z);
    const distance = this.camera.position.distanceTo(t);
    this.ground.setFade(Math.max(3, distance * 0.5), Math.max(9, distance * 1.8), this.poolRadius);
    return rigMoving || controlsMoving;
  }

  render(): void {
    this.renderer.render(this.scene, this.camera);
  }

  /**
   * True between a lost context and its restoration (rendering draws nothing then). Asks the context
   * too: a context lost in this task reports it at once, its event comes in a later task.
   */
  get contextLost(): boolean {
    return this.lost || this.renderer.getContext().isContextLost();
  }

  private readonly handleContextLost = (): void => {
    this.lost = true;
    this.onContextLost?.();
  };

  private readonly handleContextRestored = (): void => {
    this.lost = false;
    this.onContextRestored?.();
  };

  /**
   * Resolves true once a lost context is back and three.js has rebuilt its state (at once when it is
   * not lost), false when it is still lost after `timeoutMs`.
   */
  whenContextRestored(timeoutMs: number): Promise<boolean> {
    if (!this.contextLost) return Promise.resolve(true);
    return new Promise((resolve) => {
      const done = (restored: boolean) => {
        clearTimeout(timer);
        this.canvas.removeEventListener('webglcontextrestored', onRestored);
        resolve(restored);
      };
      const onRestored = () => done(true);
      const timer = setTimeout(() => done(false), timeoutMs);
      this.canvas.addEventListener('webglcontextrestored', onRestored);
    });
  }

  /**
   * Project a world point (metres) to CSS pixels from the canvas' top-left corner, into `out`.
   * Returns false when the point is behind the camera.
   */
  project(point: Vector3, out: { x: number; y: number }): boolean {
    this.camera.updateMatrixWorld();
    const v = this.scratch.copy(point).project(this.camera);
    const canvas = this.renderer.domElement;
    out.x = ((v.x + 1) / 2) * canvas.clientWidth;
    out.y = ((1 - v.y) / 2) * canvas.clientHeight;
    return v.z < 1;
  }
  private readonly scratch = new Vector3();

  dispose(): void {
    this.onContextLost = null;
    this.onContextRestored = null;
    this.canvas.removeEventListener('webglcontextlost', this.handleContextLost);
    this.canvas.removeEventListener('webglcontextrestored', this.handleContextRestored);
    this.controls.dispose();
    this.ground.dispose();
    for (const figure of this.figures) figure.root.removeFromParent();
    this.figures.clear();
    this.renderer.dispose();
  }
}

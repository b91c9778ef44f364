// Body-shape feature: the skin's body shape (MakeHuman's macro values, src/skin/shape.ts) for every
// figure of the player, and the notice for figures that cannot have a skin.
//
//   attributes  body-gender (0 female .. 1 male), body-muscle (0 .. 1), body-weight (0 .. 1);
//               default 0.5 each, the neutral average. A bad value reads as the default.
//   bodyShape   {gender, muscle, weight} read/write (writes the three attributes)
//   event       bodyshapechange
// (A figure whose skeleton is not CMU-style gets no skin: the notice feature tells, code 'skin'.)
// While a recording runs (attribute `recording`) the skins take their muscles' bulge on the main
// thread, in the very frame they draw (setSkinSynchronous).

import { setSkinShape, setSkinSynchronous } from '../../render/skin-layer.ts';
import { type BodyShape, NEUTRAL_SHAPE, parseShapeValue, SHAPE_KEYS } from '../../skin/shape.ts';
import type { PlayerFigure } from '../figures.ts';
import type { PlayerConstructor, SinewPlayerBase } from '../player-base.ts';

export const BODY_SHAPE_ATTRIBUTES: Record<keyof BodyShape, string> = {
  gender: 'body-gender',
  muscle: 'body-muscle',
  weight: 'body-weight',
};

export interface BodyShapeApi {
  bodyShape: BodyShape;
}

export function BodyShapeFeature<T extends PlayerConstructor<SinewPlayerBase>>(Base: T) {
  abstract class BodyShapeMixin extends Base implements BodyShapeApi {
    static override get observedAttributes(): string[] {
      return [...new Set([...super.observedAttributes, ...Object.values(BODY_SHAPE_ATTRIBUTES), 'recording'])];
    }

    get bodyShape(): BodyShape {
      const shape = { ...NEUTRAL_SHAPE };
      for (const key of SHAPE_KEYS)
        shape[key] = parseShapeValue(this.getAttribute(BODY_SHAPE_ATTRIBUTES[key])) ?? NEUTRAL_SHAPE[key];
      return shape;
    }

    set bodyShape(shape: BodyShape) {
      for (const key of SHAPE_KEYS) {
        const v = parseShapeValue(String(shape?.[key] ?? ''));
        if (v === null) this.removeAttribute(BODY_SHAPE_ATTRIBUTES[key]);
        else this.setAttribute(BODY_SHAPE_ATTRIBUTES[key], String(v));
      }
    }

    override attributeChangedCallback(name: string, old: string | null, value: string | null): void {
      super.attributeChangedCallback(name, old, value);
      if (name === 'recording') {
        for (const f of this.playerFigures) if (f.view) setSkinSynchronous(f.view.root, value !== null);
        return;
      }
      if (old === value || !Object.values(BODY_SHAPE_ATTRIBUTES).includes(name)) return;
      this.applyBodyShape();
      this.dispatchEvent(new Event('bodyshapechange', { bubbles: true, composed: true }));
    }

    protected override figureViewCreated(figure: PlayerFigure): void {
      // Before the layers are built, so a skin is fitted once, in the right shape.
      if (figure.view) {
        setSkinShape(figure.view.root, this.bodyShape);
        setSkinSynchronous(figure.view.root, this.hasAttribute('recording'));
      }
      super.figureViewCreated(figure);
    }

    private applyBodyShape(): void {
      const shape = this.bodyShape;
      for (const f of this.playerFigures) if (f.view) setSkinShape(f.view.root, shape);
      this.requestRender();
    }
  }
  return BodyShapeMixin;
}

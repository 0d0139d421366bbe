/* city/onstreets.js — a car's bookkeeping on open streets (route.open, issue 17), for simulation.js:
 * which street it is on and which way it heads, its progress toward the destination whichever way
 * it takes, when it settles on a new street, its wrong turns, where it last re-planned, and the
 * stall clock that lets a detour run. The per-car arrays live in the episode (fields); nothing
 * here allocates after them. Must not import anything but car, city/streets and city/navigate;
 * never touches the browser.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('city/onstreets', [
  'car',
  'city/streets',
  'city/navigate',
], function (car, streets, navigate) {
  'use strict';

  const STATUS = car.STATUS;

  /** The episode's per-car arrays for open streets (spread into its one literal). */
  function fields(count) {
    return {
      navCur: new Int32Array(count), // the street each car is on
      navAlong: new Float64Array(count), // how far along it from its a end, px
      navFwd: new Uint8Array(count), // 1: the car heads toward its street's b end
      navArc: new Int32Array(count), // the street it last settled on, as the arc driven (its edge: arc >> 1)
      navPlanArc: new Int32Array(count), // the arc whose plan it reads: its street while on the plan (planPlace)
      navPlace: new Float64Array(3), // scratch: planPlace
      navPlanBest: new Float64Array(count), // the least plan drive to go since the last re-plan
      navPending: new Int32Array(count), // the new street a car is on, not yet settled (−1: none)
      navPendingSteps: new Int32Array(count),
      wrongTurns: new Int32Array(count),
      replanX: new Float64Array(count), // where each car last turned wrong (the plan was re-made; NaN: never)
      replanY: new Float64Array(count),
      navLoc: new Float64Array(5), // scratch: streets.locate
      navToGo: new Float64Array(2), // scratch: navigate.toGoOf
    };
  }

  /** Car i starts again (simulation.js resetCar, the car already placed). */
  function resetCar(ep, i) {
    ep.wrongTurns[i] = 0;
    ep.replanX[i] = NaN;
    ep.replanY[i] = NaN;
    ep.navArc[i] = navigate.arcOf(ep.road.navStartEdge, true);
    ep.navPending[i] = -1;
    ep.navPendingSteps[i] = 0;
    ep.navPlanBest[i] = Infinity;
    if (ep.road.nav !== null) settleAtStart(ep, i);
    ep.navPlanArc[i] = ep.navArc[i];
  }

  /** Car i, just placed, is settled on the street it stands on. */
  function settleAtStart(ep, i) {
    if (!locateCar(ep, i)) return;
    ep.navArc[i] = navigate.arcOf(ep.navCur[i], ep.navFwd[i] === 1);
  }

  /** The street car i is on, how far along, and which way it heads (kept as they were when no
   * street is near); returns whether one was found (ep.navLoc holds it). */
  function locateCar(ep, i) {
    const loc = ep.navLoc;
    const cars = ep.cars;
    const nav = ep.road.nav;
    if (!streets.locate(nav, cars.x, cars.y, cars.sin, cars.cos, i, loc)) return false;
    ep.navCur[i] = loc[0];
    ep.navAlong[i] = loc[1];
    const o = loc[3] * 4; // the street's direction there against the car's heading (0 = up, as car.js)
    const dx = nav.segs[o + 2] - nav.segs[o];
    ep.navFwd[i] = dx * -cars.sin[i] + (nav.segs[o + 3] - nav.segs[o + 1]) * -cars.cos[i] >= 0 ? 1 : 0;
    return true;
  }

  /** Score bookkeeping of car i after it moved: progress is the drive to go at the start less the
   * drive to go now, on the best way from where the car is (high-water mark; checkpoints are its
   * equal shares of the route's length, as the gates are). Settling on a new street
   * (navigate.DEFAULTS.settleSteps steps on it, clear of its junctions and of other streets' roads)
   * off the satnav's plan is a wrong turn. Returns the status the car's episode ends with now
   * (FINISHED, or TIMEOUT by the stall clock), or RUNNING. */
  function scoreCar(ep, i, violating) {
    const rd = ep.road;
    const nav = rd.nav;
    const loc = ep.navLoc;
    if (locateCar(ep, i)) {
      const e = loc[0];
      const s = loc[1];
      const clear = s > nav.nodeRadius[nav.edgeA[e]] && s < nav.edgeLen[e] - nav.nodeRadius[nav.edgeB[e]];
      const fwd = ep.navFwd[i] === 1;
      if (e === ep.navPlanArc[i] >> 1 || !navigate.offArcPlan(nav, ep.navPlanArc[i], e, fwd)) {
        ep.navPlanArc[i] = navigate.arcOf(e, fwd);
      }
      if (e === ep.navArc[i] >> 1 || !clear || loc[4] !== 0) ep.navPending[i] = -1;
      else if (ep.navPending[i] !== e) {
        ep.navPending[i] = e;
        ep.navPendingSteps[i] = 1;
      } else if (++ep.navPendingSteps[i] >= navigate.DEFAULTS.settleSteps) settle(ep, i, e);
    }
    // the stall clock also restarts while the car gains on its plan (a detour after a wrong turn)
    const toGo = ep.navToGo;
    navigate.toGoOf(nav, ep.navCur, ep.navAlong, ep.navFwd, i, toGo);
    const plan = toGo[0];
    const gaining = plan < ep.navPlanBest[i] - 1;
    if (gaining) ep.navPlanBest[i] = plan;
    const L = rd.routeLengthPx;
    let p = rd.navStartToGo - toGo[1];
    if (p > L) p = L;
    if (p > ep.progress[i]) {
      if (!violating) ep.disciplined[i] += p - ep.progress[i];
      ep.progress[i] = p;
    }
    if (ep.progress[i] >= L) {
      ep.checkpoints[i] = rd.totalCheckpoints;
      return STATUS.FINISHED;
    }
    const c = Math.floor((ep.progress[i] * rd.totalCheckpoints) / L);
    if (c > ep.checkpoints[i]) {
      ep.checkpoints[i] = c;
      ep.sinceCheckpoint[i] = 0;
    } else if (gaining) ep.sinceCheckpoint[i] = 0;
    else if (++ep.sinceCheckpoint[i] >= ep.stallSteps) return STATUS.TIMEOUT;
    return STATUS.RUNNING;
  }

  /** Car i settles on street e, driving it the way it heads: a wrong turn when that leaves the
   * satnav's plan from the street it was settled on (navigate.offArcPlan); the plan from here on
   * is already known (it re-plans), and the stall clock counts its gains on the new plan. */
  function settle(ep, i, e) {
    const fwd = ep.navFwd[i] === 1;
    if (navigate.offArcPlan(ep.road.nav, ep.navArc[i], e, fwd)) {
      ep.wrongTurns[i]++;
      ep.replanX[i] = ep.cars.x[i];
      ep.replanY[i] = ep.cars.y[i];
      ep.navPlanBest[i] = Infinity;
    }
    ep.navArc[i] = navigate.arcOf(e, fwd);
    ep.navPlanArc[i] = ep.navArc[i];
    ep.navPending[i] = -1;
  }

  /** Where on the satnav's plan car i reads its route inputs and the page draws its plan from, into
   * ep.navPlace [street, arc length along it from its a end, 1 when heading toward its b end]: the
   * street it is on while that street is on the plan; while it drifts onto one that is not, without
   * settling there (a corner cut into a side street's mouth, a fork's other branch), the place
   * nearest it on the last street of the plan it was on. Only settling off the plan re-plans (settle).
   * Returns ep.navPlace. */
  function planPlace(ep, i) {
    const out = ep.navPlace;
    const a = ep.navPlanArc[i];
    const e = ep.navCur[i];
    if (e === a >> 1) {
      out[0] = e;
      out[1] = ep.navAlong[i];
      out[2] = ep.navFwd[i];
    } else {
      out[0] = a >> 1;
      streets.alongAt(ep.road.nav, a >> 1, ep.cars.x, ep.cars.y, i, out, 1);
      out[2] = (a & 1) === 0 ? 1 : 0;
    }
    return out;
  }

  return { fields, resetCar, settleAtStart, locateCar, scoreCar, planPlace };
});

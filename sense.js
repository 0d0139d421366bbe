/* sense.js — the step's sense phase for one car: what it reads where it stands. Its rays are
 * raycast.js's; beyond the paper, the route readings (the bearing of its route or satnav plan ahead) and
 * its own speed come after them. Must not import anything but roadpath, raycast, city/navigate and
 * city/onstreets; never touches the browser; allocates nothing.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('sense', [
  'roadpath',
  'raycast',
  'city/navigate',
  'city/onstreets',
], function (roadpath, raycast, navigate, onstreets) {
  'use strict';

  /** Beyond the paper (sensor.route): car i's route readings, after its rays — per look-ahead
   * distance D of its sensor's routeAheadPx (60 and 180 px unless set), the bearing of the route's
   * centre line D px beyond the car's route progress, relative to its heading, over π: 0 straight
   * ahead, +0.5 a right angle to the side of ray 0 (the left), ±1 behind. On a city route the
   * centre line is the planned (Dijkstra) route, so the readings say which way it turns at the
   * coming junction; on open streets it is the satnav's plan (city/navigate.js) from the street the
   * car is on, kept while it drifts off that plan without settling (city/onstreets.js planPlace),
   * re-made after a wrong turn. With sensor.routeGain G, a reading is G × that, clamped to [−1, 1]
   * (G = 1: the same reading, bit for bit). */
  function routeReadings(ep, i) {
    const rd = ep.road;
    const cars = ep.cars;
    const p = ep.routePoint;
    const x = cars.x[i];
    const y = cars.y[i];
    const fx = -cars.sin[i]; // the heading (0 = up, as car.js)
    const fy = -cars.cos[i];
    const o = i * ep.sensor.inputs + ep.sensor.routeBase;
    const s = sensorOf(ep, i);
    const ahead = s.routeAheadPx;
    const lane = s.routeLane;
    const gain = s.routeGain;
    const nav = rd.nav;
    const at = nav === null ? null : onstreets.planPlace(ep, i);
    for (let k = 0; k < ahead.length; k++) {
      const h = i * ahead.length + k;
      if (nav !== null) navigate.pointAhead(nav, at, ahead[k], p, lane);
      else {
        p[0] = rd.startAlong + ep.progress[i] + ahead[k];
        const seg = roadpath.pointAtInPlace(rd.path, p, ep.routeHint[h]);
        ep.routeHint[h] = seg;
        if (lane && rd.routeLanePx !== null) {
          const off = rd.routeLanePx[seg]; // right of the travel direction, as road.js places the car's start
          p[0] -= p[3] * off;
          p[1] += p[2] * off;
        }
      }
      const dx = p[0] - x;
      const dy = p[1] - y;
      const b = (gain * Math.atan2(dx * fy - dy * fx, dx * fx + dy * fy)) / Math.PI;
      ep.readings[o + k] = b > 1 ? 1 : b < -1 ? -1 : b;
    }
  }

  /** The sensor car i reads: the episode's, or in a real race of racers with different fans its own
   * (episode.js carSensors), which gives the same readings over another fan. */
  function sensorOf(ep, i) {
    return ep.carSensors === null ? ep.sensor : ep.carSensors[i];
  }

  /** Beyond the paper (sensor.speed): car i's own speed over the top speed, its last input. */
  function speedReading(ep, i) {
    ep.readings[i * ep.sensor.inputs + ep.sensor.speedBase] = ep.cars.speed[i] / ep.spec.maxSpeedPx;
  }

  /** Senses car i where it stands now: its rays (and route and speed readings) into ep.readings, as the next
   * step's sense phase would. A learner reads the state an episode ended in or was cut at. A car that has not moved
   * since, with no vehicle near, keeps its last cast (raycast.js castRays' keep): the same readings. */
  function senseCar(ep, i) {
    const nr = ep.sensor.rayCount;
    raycast.castRays(sensorOf(ep, i), ep.world, ep.cars, i, ep.readings, i * nr, ep.dists, ep.rayKinds, true);
    if (ep.sensor.route) routeReadings(ep, i);
    if (ep.sensor.speed) speedReading(ep, i);
  }

  return { sensorOf, routeReadings, speedReading, senseCar };
});

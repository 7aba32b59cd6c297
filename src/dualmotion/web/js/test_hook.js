// For tests and debugging, `window.dualmotion.state()` returns a read-only
// snapshot: stage, mode, limb, design id and name, shadows (count, on-screen
// polylines and where their numbers stand), chosen windows, which character
// is drawn (rest, motion or preview), frame, timeline ghosts, reference
// frames, whether it follows the stroke (and the path it walks and the
// stroke, on screen), the caption, what the search status says, pending
// requests, unsaved view changes (0 once every edit is acknowledged), and
// the design's balance and its toggle. Nothing else reads it.
//
//   installTestHook(page);

import { sequenceMotion } from './character.js';
import { context, contextCamera } from './context.js';
import { followedPath, follows } from './follow.js';
import { $ } from './page.js';
import { pathOnScreen } from './screen_path.js';
import { appliedKey, comOnScreen, junctionFrames, matchKey } from './sequence.js';

export function installTestHook(page) {
  window.dualmotion = Object.freeze({ state: () => snapshot(page) });
}

function snapshot(page) {
  const { state, ui, design, shadows, character, preview, player, timeline, reference } = page;
  const c = context(page);
  return structuredClone({
    mode: state.mode, stage: state.stage, limb: state.limb, target: ui.target, tool: ui.tool,
    context: c.kind, design: design.id, designName: design.design?.name ?? null, revision: design.design?.revision ?? null,
    canUndo: !!design.design?.can_undo, canRedo: !!design.design?.can_redo,
    shadows: shadows.count, shadowWindows: shadows.matches.map(matchKey),
    shadowKind: !shadows.count ? null : shadows.matches[0].segments ? 'sequence' : 'window',
    shadowPaths: shadows.screen, shadowMarkers: shadows.markers, hovered: ui.hovered, limbPath: page.limbPath.onScreen(contextCamera(page, c)),
    previewing: preview && character?.motion === preview ? shadows.matches[ui.hovered]?.window ?? null : null,
    sequence: !state.sequence ? null : {
      segments: state.sequence.segments, segment: state.sequence.segment, junctions: junctionFrames(state.sequence.segments),
      key: appliedKey(state), path: sequenceMotion(page) && comOnScreen(sequenceMotion(page), contextCamera(page, c)),
      limbs: Object.fromEntries(Object.entries(state.sequence.limbs ?? {}).map(([l, r]) => [l, r.pieces])),
    },
    queryTimes: page.queryTimes,
    follow: {
      on: follows(state), toggle: $('follow').checked, bend: page.motion?.follow ?? null,
      walked: followedPath(page, contextCamera(page, c)), stroke: page.stroke && pathOnScreen(page.stroke, contextCamera(page, c)),
    },
    caption: $('candidate').hidden ? '' : $('candidate').textContent,
    chosen: { global: state.global?.window ?? null, limbs: Object.fromEntries(Object.entries(state.limbs).map(([l, r]) => [l, r.window])) },
    placement: state.global?.placement ?? null,
    frame: player.frame, frames: player.frames, playing: player.playing,
    character: !character ? null : character.motion === page.rest ? 'rest' : character.motion === preview ? 'preview' : 'motion',
    mannequin: !!character?.showingMannequin,
    balance: state.balance !== false, balanceToggle: $('balance').checked,
    timelineGhosts: timeline.count, timelineJunctions: timeline.junctionCount, reference: reference.motion ? reference.motion.frames : 0,
    search: page.search.message(),
    pending: page.pending + design.busy + (design.cameraState ? 1 : 0), drawing: !!page.session, hint: $('hint').hidden ? '' : $('hint').textContent,
    camera: contextCamera(page, c), canvas: { width: page.view.size.width, height: page.view.size.height },
  });
}

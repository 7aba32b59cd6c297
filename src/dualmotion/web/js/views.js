// What shows the state, registered once by main.js and called by what changes the state: so the
// state (design_state.js) and the controls that change it (follow.js, the character as its motion
// arrives) need not import the views that show it, and no module imports itself in a circle.
//
//   showWith(syncShadows, refreshMotion);  refreshWith(refreshUi);   // main.js, before anything runs
//   showState(page);      // page.state changed: its shadows, then the character, in that order
//   refreshPanels(page);  // the toolbar, hint, caption and status line

const shown = [];
const refreshed = [];

/** Register views to run, in this order, whenever a new state is shown. */
export const showWith = (...views) => { shown.push(...views); };

/** Register views to run whenever the panels should show the state anew. */
export const refreshWith = (...views) => { refreshed.push(...views); };

/** Show `page.state`: every view registered with showWith. */
export const showState = (page) => shown.forEach((view) => view(page));

/** Show the state in the panels: every view registered with refreshWith. */
export const refreshPanels = (page) => refreshed.forEach((view) => view(page));

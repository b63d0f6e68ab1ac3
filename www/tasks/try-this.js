// The "Try this" panel every lab gets: its guided activities (activities.js), each a share link
// (share.js: the page's hash carries the activity's config, `#maze={...}`, plus `activity=<id>`),
// so following one rebuilds the lab as a shared link does and the panel shows the activity's
// question, what to try, what to look at and why. A page opened at such a link, or an element
// with `activity="<id>"`, opens the activity at once.
import { el } from './ui.js';
import { shareLink } from '../share.js';
import { activitiesFor, findActivity } from './activities.js';

// The activity id a link carries in the page's hash, or null.
const idInHash = (hash) => new URLSearchParams(hash.replace(/^#/, '')).get('activity');

/**
 * The activity the page opens for `element` (a <snake-lab>): a link's (its hash's `activity`
 * entry, when it is this lab's task: a page of several labs shares one hash), else the element's
 * `activity` attribute, else null. An unknown id, or an attribute naming another lab's activity,
 * is an Error naming `activity`.
 */
export function openedActivity(element, hash = location.hash) {
  const linked = idInHash(hash);
  if (linked !== null) {
    const activity = findActivity(linked);
    if (activity.task === element.task) return activity;
  }
  const id = element.getAttribute('activity');
  if (id === null) return null;
  const activity = findActivity(id);
  if (activity.task !== element.task) throw new Error(`activity: '${id}' is an activity of the ${activity.task} lab, not of ${element.task}`);
  return activity;
}

/** The link that opens `activity` on the page at `href`: its config and id in the hash. */
export function activityLink(activity, href = location.href) {
  const url = new URL(shareLink(activity.task, activity.config, href));
  const params = new URLSearchParams(url.hash.replace(/^#/, ''));
  params.set('activity', activity.id);
  url.hash = params.toString();
  return url.href;
}

/** The panel: the lab's activities as links, and the open one's card. */
export class TryThis {
  constructor(lab) {
    this.lab = lab;
    const list = activitiesFor(lab.task);
    this.card = el('div', { class: 'activity-card', hidden: '' });
    this.links = list.map((a) => el('a', { href: activityLink(a), 'data-activity': a.id }, a.title));
    this.element = el('details', { class: 'settings-box try-this', part: 'try-this' },
      el('summary', {}, 'Try this'),
      this.card,
      el('ul', { class: 'activities' }, ...this.links.map((a) => el('li', {}, a))));
    this.element.hidden = list.length === 0;
  }

  /** Shows `activity` (or nothing), opening the panel on it. */
  show(activity) {
    this.current = activity;
    for (const a of this.links) {
      if (a.dataset.activity === activity?.id) a.setAttribute('aria-current', 'true');
      else a.removeAttribute('aria-current');
    }
    if (!activity) {
      this.card.hidden = true;
      return;
    }
    const part = (label, text) => el('p', {}, el('strong', {}, `${label} `), text);
    this.card.replaceChildren(el('h3', {}, activity.title),
      part('Predict:', activity.predict), part('Try:', activity.action),
      part('Look at:', activity.look),
      el('details', {}, el('summary', {}, 'Why?'), el('p', {}, activity.why)));
    this.card.hidden = false;
    this.element.open = true;
  }
}

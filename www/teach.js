// The teacher page (teach.html): every lab's guided activities (tasks/activities.js) with the
// lab's source paper, each with its link (the robot's page opened on the activity, through the
// share link's hash: tasks/try-this.js) and its embed code (one script tag and one element with
// `activity="…"`).
import { ACTIVITIES, LABS } from './tasks/activities.js';
import { activityLink } from './tasks/try-this.js';
import { el } from './tasks/ui.js';

const script = new URL('./snake-lab.js', import.meta.url).href;
const embed = (a) => `<script type="module" src="${script}"></script>\n<snake-lab task="${a.task}" activity="${a.id}"></snake-lab>`;

const robots = document.getElementById('robots');
for (const lab of LABS) {
  const page = new URL(lab.page, import.meta.url).href;
  robots.append(el('section', { id: lab.task },
    el('h3', {}, lab.robot),
    el('p', { class: 'paper' }, `Source: ${lab.paper}.`),
    ...ACTIVITIES.filter((a) => a.task === lab.task).map((a) => el('article', { class: 'activity', id: a.id },
      el('h4', {}, a.title, ' · ', el('a', { href: activityLink(a, page), 'data-activity': a.id }, 'Open')),
      el('p', {}, el('strong', {}, 'Predict: '), a.predict),
      el('p', {}, el('strong', {}, 'Try: '), a.action),
      el('p', {}, el('strong', {}, 'Look at: '), a.look),
      el('p', {}, el('strong', {}, 'Why: '), a.why),
      el('label', {}, 'Embed code ', el('textarea', { class: 'embed', readonly: '', rows: '2' }, embed(a)))))));
}

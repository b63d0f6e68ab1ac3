// Shared by the browser tests (not a test file itself): each task's embed page (the index page
// holds one lab of every task too).
export const EMBEDS = {
  maze: '/www/embed-example.html',
  crawler: '/www/embed-crawler.html',
  'light-snake': '/www/embed-light-snake.html',
  'snake-game': '/www/embed-snake-game.html',
  codesign: '/www/embed-codesign.html',
};

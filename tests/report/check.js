// check.js: appended to a copy of report.html by check_report.sh. After the page has loaded, it counts the
// images that decoded and every resource the page fetched, and writes one line the script greps from the DOM.
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0, bad = [];
  for (var i = 0; i < imgs.length; i++) {
    if (imgs[i].complete && imgs[i].naturalWidth > 0) { ok++; } else { bad.push(imgs[i].alt || String(i)); }
  }
  var urls = performance.getEntriesByType('resource').map(function (e) { return e.name; });
  var line = document.createElement('pre');
  line.id = 'ds-check';
  line.textContent = 'DSCHECK images=' + imgs.length + ' loaded=' + ok + ' fetched=' + urls.length +
    ' bad=[' + bad.join(',') + '] urls=[' + urls.join(' ') + ']';
  document.body.appendChild(line);
});

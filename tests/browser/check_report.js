// check_report.js -- loaded by a copy of the demo's index.html in a headless browser
// (tests/browser/check_report.sh): once the page and every video have loaded (or failed),
// appends one line per image and video to the page, "LAKECAST-OK img NAME WxH" or
// "LAKECAST-FAIL ...", and "LAKECAST-DONE N images M videos"; --dump-dom prints them.
(function () {
    function report() {
        var out = [];
        var imgs = document.images;
        for (var i = 0; i < imgs.length; ++i) {
            var im = imgs[i];
            var ok = im.complete && im.naturalWidth > 0 && im.naturalHeight > 0;
            out.push((ok ? 'LAKECAST-OK img ' : 'LAKECAST-FAIL img ') + im.getAttribute('src') +
                     ' ' + im.naturalWidth + 'x' + im.naturalHeight);
        }
        var vids = document.getElementsByTagName('video');
        for (var j = 0; j < vids.length; ++j) {
            var v = vids[j];
            var vok = v.readyState >= 2 && v.videoWidth > 0 && !v.error;
            out.push((vok ? 'LAKECAST-OK video ' : 'LAKECAST-FAIL video ') +
                     v.getAttribute('src') + ' ' + v.videoWidth + 'x' + v.videoHeight +
                     ' readyState ' + v.readyState + (v.error ? ' error ' + v.error.code : ''));
        }
        out.push('LAKECAST-DONE ' + imgs.length + ' images ' + vids.length + ' videos');
        var pre = document.createElement('pre');
        pre.id = 'lakecast-check';
        pre.textContent = '\n' + out.join('\n') + '\n';
        document.body.appendChild(pre);
    }
    window.addEventListener('load', function () {
        var vids = document.getElementsByTagName('video');
        var pending = vids.length;
        if (!pending) {
            report();
            return;
        }
        var one = function () {
            if (--pending === 0) report();
        };
        for (var j = 0; j < vids.length; ++j) {
            var v = vids[j];
            if (v.readyState >= 2 || v.error) {
                one();
                continue;
            }
            v.addEventListener('loadeddata', one, {once: true});
            v.addEventListener('error', one, {once: true});
            v.load();
        }
    });
})();

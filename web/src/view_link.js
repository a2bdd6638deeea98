// The view in the URL's fragment, so that a link reopens it: the saved view's JSON (the
// library's format, include/isocast/view.h, which the module reads back) with the page's pan and
// image size, and the time step shown.
export function writeLink(state) {
  const link = {view: state.view, pan: state.pan, size: state.size,
                step: state.info ? state.info.time_step : 0};
  history.replaceState(null, "", "#" + encodeURIComponent(JSON.stringify(link)));
}

// {view, pan, size, step} from the fragment, or null when there is none or it is not ours.
export function readLink() {
  if (location.hash.length < 2) return null;
  try {
    const link = JSON.parse(decodeURIComponent(location.hash.slice(1)));
    return link && link.view ? link : null;
  } catch {
    return null;
  }
}

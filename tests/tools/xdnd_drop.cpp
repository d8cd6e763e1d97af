// SPDX-License-Identifier: MIT
// xdnd_drop WINDOW X Y FILE...: drops FILEs on X window WINDOW (decimal id) at root position
// (X, Y) as a file manager does, by the XDND protocol (freedesktop.org, version 5): Enter,
// Position, the target's Status, Drop, the uri-list handed over as the XdndSelection, Finished.
// xdotool sends no drops; this is the GUI tests' drag-and-drop source. Exit 0 once the target
// said Finished (accepted), 1 on refusal or a 10 s timeout, 2 on bad arguments.
#include <X11/Xatom.h>
#include <X11/Xlib.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <poll.h>
#include <time.h>

namespace {

double now() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

std::string percentEncoded(const std::string& path) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : path) {
    if (std::isalnum(c) || std::strchr("/-_.~", c)) {
      out += char(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: xdnd_drop WINDOW X Y FILE...\n");
    return 2;
  }
  Display* dpy = XOpenDisplay(nullptr);
  if (!dpy) {
    std::fprintf(stderr, "xdnd_drop: cannot open the display\n");
    return 2;
  }
  const Window target = Window(std::strtoul(argv[1], nullptr, 10));
  const int x = std::atoi(argv[2]), y = std::atoi(argv[3]);
  std::string uris;
  for (int i = 4; i < argc; ++i) {
    char real[4096];
    const char* p = realpath(argv[i], real) ? real : argv[i];
    uris += "file://" + percentEncoded(p) + "\r\n";
  }
  auto atom = [&](const char* name) { return XInternAtom(dpy, name, False); };
  const Atom aware = atom("XdndAware"), enter = atom("XdndEnter"), position = atom("XdndPosition"),
             status = atom("XdndStatus"), drop = atom("XdndDrop"), finished = atom("XdndFinished"),
             leave = atom("XdndLeave"), selection = atom("XdndSelection"), copy = atom("XdndActionCopy"),
             uriList = atom("text/uri-list");

  // The target must say it takes drops, and which protocol version.
  Atom type = None;
  int format = 0;
  unsigned long count = 0, after = 0;
  unsigned char* data = nullptr;
  if (XGetWindowProperty(dpy, target, aware, 0, 1, False, XA_ATOM, &type, &format, &count, &after, &data) != Success ||
      count == 0) {
    std::fprintf(stderr, "xdnd_drop: window %lu is not XdndAware\n", target);
    return 1;
  }
  const long version = std::min(5L, long(*reinterpret_cast<Atom*>(data)));
  XFree(data);

  const Window source = XCreateSimpleWindow(dpy, DefaultRootWindow(dpy), 0, 0, 1, 1, 0, 0, 0);
  XSetSelectionOwner(dpy, selection, source, CurrentTime);
  auto send = [&](Atom message, long l1, long l2, long l3, long l4) {
    XEvent e{};
    e.xclient.type = ClientMessage;
    e.xclient.window = target;
    e.xclient.message_type = message;
    e.xclient.format = 32;
    e.xclient.data.l[0] = long(source);
    e.xclient.data.l[1] = l1;
    e.xclient.data.l[2] = l2;
    e.xclient.data.l[3] = l3;
    e.xclient.data.l[4] = l4;
    XSendEvent(dpy, target, False, NoEventMask, &e);
    XFlush(dpy);
  };
  send(enter, version << 24, long(uriList), 0, 0);
  send(position, 0, (long(x) << 16) | long(y & 0xffff), CurrentTime, long(copy));

  bool dropped = false;
  const double deadline = now() + 10;
  while (now() < deadline) {
    if (!XPending(dpy)) {
      pollfd p{ConnectionNumber(dpy), POLLIN, 0};
      poll(&p, 1, 50);
      continue;
    }
    XEvent e;
    XNextEvent(dpy, &e);
    if (e.type == ClientMessage && Atom(e.xclient.message_type) == status && !dropped) {
      if (!(e.xclient.data.l[1] & 1)) {
        std::fprintf(stderr, "xdnd_drop: the target refused the drop\n");
        send(leave, 0, 0, 0, 0);
        return 1;
      }
      send(drop, 0, CurrentTime, 0, 0);
      dropped = true;
    } else if (e.type == SelectionRequest) {
      // The target asks for the data: the uri-list, on the property it named.
      const XSelectionRequestEvent& r = e.xselectionrequest;
      XEvent reply{};
      reply.xselection.type = SelectionNotify;
      reply.xselection.requestor = r.requestor;
      reply.xselection.selection = r.selection;
      reply.xselection.target = r.target;
      reply.xselection.time = r.time;
      reply.xselection.property = None;
      if (r.target == uriList) {
        XChangeProperty(dpy, r.requestor, r.property, uriList, 8, PropModeReplace,
                        reinterpret_cast<const unsigned char*>(uris.data()), int(uris.size()));
        reply.xselection.property = r.property;
      }
      XSendEvent(dpy, r.requestor, False, NoEventMask, &reply);
      XFlush(dpy);
    } else if (e.type == ClientMessage && Atom(e.xclient.message_type) == finished) {
      std::printf("dropped %d file(s) on window %lu\n", argc - 4, target);
      XCloseDisplay(dpy);
      return 0;
    }
  }
  std::fprintf(stderr, "xdnd_drop: no %s from window %lu within 10 s\n", dropped ? "XdndFinished" : "XdndStatus",
               target);
  return 1;
}

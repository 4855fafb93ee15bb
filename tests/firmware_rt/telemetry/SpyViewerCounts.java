// lcm-spy's "Undecodable" column when a channel's viewer opens, measured on the
// real thing: lcm.spy.Spy (Debian's lcm.jar) runs in this JVM with its window on
// the X display, a running stiffrt publishes, and each state channel's viewer is
// opened by a double click on its row (java.awt.Robot, as a user does it).
//   java -cp LCM_JAR:TYPES_JAR:JCHART2D_JAR SpyViewerCounts.java   (LCM's default URL)
// Checks, for STIFFRT_JOINT_STATE and STIFFRT_CARTESIAN_STATE:
//   - the count lcm-spy's table shows is 0 before the viewer opens;
//   - every message decodes with the generated classes (a second subscriber here);
//   - once the viewer is showing, the count stays put for 1000 more messages,
//     while the viewer draws every element of every field (the 2-D sfe_axes
//     included: its rows are what lcm-spy keys its sparklines by);
//   - every exception thrown under lcm-spy's receive handler (recorded by Java
//     Flight Recorder) is a NullPointerException in ObjectPanel.setObject, and
//     there are exactly as many as the count rose: the count is that race, where
//     Spy.createViewer stores the panel before the panel is in a window;
//   - ObjectPanel.setObject on a panel with no window throws that exception, and
//     does not once the panel is in a frame.
// Prints the counts; exit 1 with the reason on any failed check.
import java.awt.Point;
import java.awt.Rectangle;
import java.awt.Robot;
import java.awt.event.InputEvent;
import java.lang.reflect.Field;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.HashSet;
import java.util.List;
import java.util.Map;
import java.util.Set;
import java.util.concurrent.atomic.AtomicInteger;
import java.util.concurrent.atomic.AtomicReference;
import javax.swing.JFrame;
import javax.swing.JScrollPane;
import javax.swing.JTable;
import javax.swing.SwingUtilities;
import jdk.jfr.Recording;
import jdk.jfr.consumer.RecordedEvent;
import jdk.jfr.consumer.RecordedFrame;
import jdk.jfr.consumer.RecordingFile;
import lcm.lcm.LCM;
import lcm.spy.ChannelData;
import lcm.spy.ObjectPanel;
import lcm.spy.Spy;

public class SpyViewerCounts {
  static final String JOINT = "STIFFRT_JOINT_STATE", CARTESIAN = "STIFFRT_CARTESIAN_STATE";
  static final long WAIT_MS = 30000;  // a bound for each wait below, not a timing check
  static int failures = 0, viewersOpened = 0;
  static final AtomicInteger decoded = new AtomicInteger(), decodeFailures = new AtomicInteger();
  static final AtomicInteger uncaught = new AtomicInteger();
  static final AtomicReference<stiffrt_lcm.joint_state> lastJoint = new AtomicReference<>();
  static final AtomicReference<stiffrt_lcm.cartesian_state> lastCartesian = new AtomicReference<>();

  static void check(boolean ok, String what) {
    if (!ok) { System.out.println("FAIL: " + what); failures++; }
  }

  interface Condition { boolean holds() throws Exception; }

  static boolean waitFor(Condition c) throws Exception {
    long end = System.currentTimeMillis() + WAIT_MS;
    while (System.currentTimeMillis() < end) {
      if (c.holds()) return true;
      Thread.sleep(20);
    }
    return c.holds();
  }

  static Object field(Object o, String name) throws Exception {
    Field f = o.getClass().getDeclaredField(name);
    f.setAccessible(true);
    return f.get(o);
  }

  static ChannelData channel(Spy spy, String name) throws Exception {
    @SuppressWarnings("unchecked") List<ChannelData> list = (List<ChannelData>) field(spy, "channelList");
    synchronized (list) {
      for (ChannelData cd : list) if (cd.name.equals(name)) return cd;
    }
    return null;
  }

  // The "Undecodable" cell of the channel's row, as lcm-spy's table shows it.
  static int shownUndecodable(JTable table, String name) throws Exception {
    AtomicReference<String> cell = new AtomicReference<>();
    SwingUtilities.invokeAndWait(() -> {
      int col = table.getColumnModel().getColumnIndex("Undecodable");
      for (int row = 0; row < table.getRowCount(); row++)
        if (name.equals(table.getValueAt(row, 0))) cell.set(String.valueOf(table.getValueAt(row, col)).trim());
    });
    if (cell.get() == null) throw new IllegalStateException("no row " + name + " in lcm-spy's table");
    return Integer.parseInt(cell.get());
  }

  static void doubleClickRow(JTable table, String name) throws Exception {
    AtomicReference<Point> at = new AtomicReference<>();
    SwingUtilities.invokeAndWait(() -> {
      for (int row = 0; row < table.getRowCount(); row++) {
        if (!name.equals(table.getValueAt(row, 0))) continue;
        Rectangle cell = table.getCellRect(row, 0, true);
        Point origin = table.getLocationOnScreen();
        at.set(new Point(origin.x + cell.x + cell.width / 2, origin.y + cell.y + cell.height / 2));
      }
    });
    // Both clicks at once: waiting for an idle event queue between them (a
    // viewer repaints at the message rate) can exceed the double-click interval.
    Robot robot = new Robot();
    robot.mouseMove(at.get().x, at.get().y);
    robot.waitForIdle();
    for (int i = 0; i < 2; i++) {
      robot.mousePress(InputEvent.BUTTON1_DOWN_MASK);
      robot.mouseRelease(InputEvent.BUTTON1_DOWN_MASK);
    }
  }

  // The element names lcm-spy's viewer has drawn (its sparklines, one per number).
  static Set<String> drawnNames(ObjectPanel panel) throws Exception {
    Set<String> names = new HashSet<>();
    SwingUtilities.invokeAndWait(() -> {
      try {
        for (Object section : (List<?>) field(panel, "sections"))
          names.addAll(((Map<String, ?>) field(section, "sparklines")).keySet());
      } catch (Exception e) { throw new RuntimeException(e); }
    });
    return names;
  }

  static Set<String> expectedNames(String channel) {
    Set<String> names = new HashSet<>();
    if (channel.equals(JOINT)) {
      int n = lastJoint.get().n;
      for (String f : new String[] {"q_rad", "qd_rad_s", "tau_meas_Nm", "tau_cmd_Nm", "saturated", "stale",
                                    "drive_temperature_C", "rotor_temperature_C"})  // rotor: NaN on MIT drives
        for (int i = 0; i < n; i++) names.add(f + "[" + i + "]");
    } else {
      int m = lastCartesian.get().m;
      for (String f : new String[] {"x", "x0", "error", "f", "disturbance_dir", "sfe_semi_axes_m"})
        for (int i = 0; i < m; i++) names.add(f + "[" + i + "]");
      for (int i = 0; i < m; i++)
        for (int j = 0; j < m; j++) names.add("sfe_axes[" + i + "][" + j + "]");
      names.add("sigma_m");
      names.add("sfr_margin_m");
    }
    return names;
  }

  // Opens the channel's viewer and returns how much the shown count rose.
  static int openViewer(Spy spy, JTable table, String name) throws Exception {
    ChannelData cd = channel(spy, name);
    check(shownUndecodable(table, name) == 0, name + ": Undecodable is not 0 before its viewer opens");
    doubleClickRow(table, name);
    if (!waitFor(() -> cd.viewerFrame != null && cd.viewerFrame.isShowing())) {
      check(false, name + ": no viewer window after a double click on its row");
      return 0;
    }
    // There is no window manager: move the viewer off lcm-spy's table, whose
    // next row is clicked after this one.
    int slot = viewersOpened++;
    SwingUtilities.invokeAndWait(() -> cd.viewerFrame.setLocation(820, 420 * slot));
    int atOpen = shownUndecodable(table, name);
    long received = cd.nreceived;
    Set<String> expected = expectedNames(name);
    check(waitFor(() -> cd.nreceived >= received + 1000 && drawnNames(cd.viewer).containsAll(expected)),
          name + ": the viewer did not draw every element within 1000 messages; missing: "
              + missing(expected, drawnNames(cd.viewer)));
    int after = shownUndecodable(table, name);
    check(after == atOpen, name + ": Undecodable rose from " + atOpen + " to " + after + " with the viewer open");
    System.out.printf("%s: Undecodable 0 before the viewer, %d once it showed, %d after %d more messages; "
                      + "the viewer drew all %d elements%n",
                      name, atOpen, after, cd.nreceived - received, expected.size());
    return atOpen;
  }

  static Set<String> missing(Set<String> expected, Set<String> drawn) {
    Set<String> m = new HashSet<>(expected);
    m.removeAll(drawn);
    return m;
  }

  static boolean hasFrame(RecordedEvent e, String method) {
    if (e.getStackTrace() == null) return false;
    for (RecordedFrame f : e.getStackTrace().getFrames())
      if ((f.getMethod().getType().getName() + "." + f.getMethod().getName()).equals(method)) return true;
    return false;
  }

  // The mechanism on its own: setObject needs the panel's window.
  static void setObjectNeedsAWindow(Spy spy) throws Exception {
    Object chartData = field(spy, "chartData");
    for (Object msg : new Object[] {lastJoint.get(), lastCartesian.get()}) {
      ObjectPanel panel = new ObjectPanel("check", (lcm.spy.ChartData) chartData);
      boolean threw = false;
      try { panel.setObject(msg, System.nanoTime() / 1000); } catch (NullPointerException e) { threw = true; }
      check(threw, msg.getClass().getName() + ": setObject on a panel with no window did not throw");
      JFrame frame = new JFrame("check");
      frame.add(new JScrollPane(panel));
      try { panel.setObject(msg, System.nanoTime() / 1000); } catch (RuntimeException e) {
        check(false, msg.getClass().getName() + ": setObject in a frame threw " + e);
      }
      frame.dispose();
    }
  }

  public static void main(String[] args) {
    try {
      run();
    } catch (Throwable e) {  // the AWT threads would keep the JVM alive
      System.out.println("FAIL: " + e);
      e.printStackTrace(System.out);
      System.exit(1);
    }
  }

  static void run() throws Exception {
    Thread.setDefaultUncaughtExceptionHandler((t, e) -> {
      uncaught.incrementAndGet();
      System.out.println("uncaught in " + t.getName() + ": " + e);
    });
    Path jfr = Files.createTempFile("spy-viewer", ".jfr");
    Recording rec = new Recording();
    rec.enable("jdk.JavaExceptionThrow").withStackTrace();
    rec.start();

    LCM ours = new LCM();
    ours.subscribe("STIFFRT_(JOINT|CARTESIAN)_STATE", (lcm, ch, in) -> {
      try {
        if (ch.equals(JOINT)) lastJoint.set(new stiffrt_lcm.joint_state(in));
        else lastCartesian.set(new stiffrt_lcm.cartesian_state(in));
        decoded.incrementAndGet();
      } catch (java.io.IOException e) { decodeFailures.incrementAndGet(); }
    });
    Spy spy = new Spy(null);  // what lcm-spy's main does without --lcm-url
    JTable table = (JTable) field(spy, "channelTable");
    for (String name : new String[] {JOINT, CARTESIAN}) {
      check(waitFor(() -> { ChannelData cd = channel(spy, name); return cd != null && cd.nreceived >= 500; }),
            name + ": lcm-spy did not receive 500 messages");
    }
    check(waitFor(() -> lastJoint.get() != null && lastCartesian.get() != null), "nothing decoded here");
    if (failures > 0) System.exit(1);

    int rose = openViewer(spy, table, JOINT) + openViewer(spy, table, CARTESIAN);
    setObjectNeedsAWindow(spy);
    rec.stop();
    rec.dump(jfr);
    ours.close();

    int raceNpes = 0, otherInHandler = 0;
    for (RecordedEvent e : RecordingFile.readAllEvents(jfr)) {
      if (!hasFrame(e, "lcm.spy.Spy$MySubscriber.messageReceived")) continue;
      String cls = e.getClass("thrownClass").getName();
      if (cls.equals("java.lang.NullPointerException") && hasFrame(e, "lcm.spy.ObjectPanel.setObject")) raceNpes++;
      else { otherInHandler++; System.out.println("thrown under messageReceived: " + cls + " " + e.getString("message")); }
    }
    Files.deleteIfExists(jfr);
    check(decodeFailures.get() == 0, decodeFailures.get() + " messages did not decode with the generated classes");
    check(otherInHandler == 0, otherInHandler + " other exceptions under lcm-spy's receive handler");
    check(raceNpes == rose, "lcm-spy's counts rose by " + rose + ", but " + raceNpes
                               + " NullPointerExceptions were thrown in ObjectPanel.setObject");
    check(uncaught.get() == 0, uncaught.get() + " uncaught exceptions (the viewers' drawing included)");
    System.out.printf("decoded here: %d messages, 0 failures; NullPointerExceptions in ObjectPanel.setObject under "
                      + "Spy's receive handler: %d = the counts' rise %d; other exceptions there: %d%n",
                      decoded.get(), raceNpes, rose, otherInHandler);
    System.out.println(failures == 0 ? "ok: lcm-spy viewers" : failures + " checks failed");
    System.exit(failures == 0 ? 0 : 1);
  }
}

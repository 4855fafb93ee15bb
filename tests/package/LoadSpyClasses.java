// Loads (and initialises) the classes lcm-spy needs to decode stiffrt's
// channels and to draw its plots, from the class path stiffrt-lcm-spy builds.
// Without jchart2d lcm.spy.ZoomableChartScrollWheel fails to load: the plots
// are what scripts/install-deps and the package's Recommends add.
public class LoadSpyClasses {
  public static void main(String[] args) throws Exception {
    String[] classes = {"lcm.spy.Spy", "lcm.spy.ChartData", "lcm.spy.ZoomableChartScrollWheel",
                        "info.monitorenter.gui.chart.Chart2D", "stiffrt_lcm.joint_state",
                        "stiffrt_lcm.cartesian_state", "stiffrt_lcm.timing_stats", "stiffrt_lcm.event",
                        "stiffrt_lcm.command"};
    for (String c : classes) Class.forName(c, true, LoadSpyClasses.class.getClassLoader());
    System.out.println("ok: " + classes.length + " classes");
  }
}

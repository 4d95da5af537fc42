// Runs LCM's own lcm.spy.Spy (the lcm-spy window) in this JVM and reads its
// channel table - what a user sees in the Channel, Type, Num Msgs and
// Undecodable columns - after the given seconds.  A channel whose type lcm-spy
// did not find shows "?? <fingerprint>" in the Type column.
//   java -cp lcm.jar:jchart2d.jar:lcmtypes.jar SpyProbe.java URL SECONDS CHANNEL...
// Prints one "ROW channel type received undecodable" line per table row, then
// "DECODED n of m" for the channels asked for; exit 0 when every one of them
// appeared with a type and messages that all decoded.
import java.lang.reflect.Field;
import java.util.HashSet;
import java.util.Set;
import javax.swing.table.TableModel;

public class SpyProbe {
  public static void main(String[] args) throws Exception {
    String url = args[0];
    long deadline = System.currentTimeMillis() + (long) (Double.parseDouble(args[1]) * 1000);
    Set<String> wanted = new HashSet<>();
    for (int i = 2; i < args.length; ++i) wanted.add(args[i]);

    lcm.spy.Spy spy = new lcm.spy.Spy(url);
    Field f = lcm.spy.Spy.class.getDeclaredField("_channelTableModel");
    f.setAccessible(true);
    TableModel table = (TableModel) f.get(spy);

    Set<String> decoded = new HashSet<>();
    StringBuilder rows = new StringBuilder();
    while (true) {
      decoded.clear();
      rows.setLength(0);
      synchronized (spy) {
        for (int r = 0; r < table.getRowCount(); ++r) {
          String channel = String.valueOf(table.getValueAt(r, 0));
          String type = String.valueOf(table.getValueAt(r, 1));
          long received = Long.parseLong(String.valueOf(table.getValueAt(r, 2)).trim());
          long undecodable = Long.parseLong(String.valueOf(table.getValueAt(r, 7)).trim());
          rows.append("ROW ").append(channel).append(' ').append(type.replace(' ', '_')).append(' ')
              .append(received).append(' ').append(undecodable).append('\n');
          if (wanted.contains(channel) && !type.startsWith("??") && received > 0 && undecodable == 0)
            decoded.add(channel);
        }
      }
      if (decoded.size() == wanted.size() || System.currentTimeMillis() > deadline) break;
      Thread.sleep(250);
    }
    System.out.print(rows);
    System.out.println("DECODED " + decoded.size() + " of " + wanted.size());
    System.out.flush();
    Runtime.getRuntime().halt(decoded.size() == wanted.size() ? 0 : 1);
  }
}

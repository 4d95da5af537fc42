// Decodes files of C++-encoded LCM messages with the Java classes from
// build/lcmtypes.jar (what lcm-spy uses) and re-encodes them; prints
// "OK <type>" when the bytes come back identical, "BAD <type> <why>" if not.
// Each argument is a path .../<type>.bin.  Run: java -cp lcm.jar:lcmtypes.jar JavaDecode.java FILES
import java.io.ByteArrayOutputStream;
import java.io.DataOutputStream;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.Arrays;
import lcm.lcm.LCMEncodable;

public class JavaDecode {
  public static void main(String[] args) throws Exception {
    for (String arg : args) {
      Path path = Path.of(arg);
      String type = path.getFileName().toString().replaceAll("\\.bin$", "");
      try {
        byte[] bytes = Files.readAllBytes(path);
        Class<?> cls = Class.forName("vn." + type);
        LCMEncodable msg = (LCMEncodable) cls.getConstructor(byte[].class).newInstance((Object) bytes);
        ByteArrayOutputStream out = new ByteArrayOutputStream();
        msg.encode(new DataOutputStream(out));
        if (Arrays.equals(out.toByteArray(), bytes)) {
          System.out.println("OK " + type);
        } else {
          System.out.println("BAD " + type + " re-encoded " + out.size() + " bytes differ from " + bytes.length);
        }
      } catch (Exception e) {
        Throwable cause = e.getCause() != null ? e.getCause() : e;
        System.out.println("BAD " + type + " " + cause);
      }
    }
  }
}
